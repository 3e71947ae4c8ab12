% Tests of HenyeyGreenstein(n, g): shape, class and every value against a float64 evaluation
% of SPEC §7 written here, and the argument errors.

%!function T = reference(n, g)
%!  T = zeros(n, n, n);
%!  for a = 0:n-1
%!    for b = 0:n-1
%!      for c = 0:n-1
%!        al = a * pi / n; be = b * pi / n; ga = c * pi / n;
%!        lo = [sin(al); 0; cos(al)];
%!        li = [sin(be); 0; cos(be)];
%!        Rx = [1 0 0; 0 cos(ga) -sin(ga); 0 sin(ga) cos(ga)];
%!        ct = (Rx * lo)' * li;
%!        % stored at linear index c*n^2 + a*n + b: MATLAB's (b+1, a+1, c+1)
%!        T(b + 1, a + 1, c + 1) = (1 / (4 * pi)) * (1 - g^2) / (1 + g^2 - 2 * g * ct)^1.5;
%!      end
%!    end
%!  end
%!endfunction

%!test
%! T = HenyeyGreenstein(8);
%! assert(size(T), [8 8 8]);
%! assert(class(T), 'single');
%! assert(double(T), reference(8, 0.8), -1e-5);

%!test
%! assert(double(HenyeyGreenstein(5, -0.3)), reference(5, -0.3), -1e-5);
%! assert(double(HenyeyGreenstein(4, 0)), ones(4, 4, 4) / (4 * pi), -1e-6);

%!test  % usable as an illumination volume
%! v = Volume(HenyeyGreenstein(16));
%! assert(v.size(), [16 16 16]);

%!error id=volren:invalidArgument HenyeyGreenstein(8, 1.5)
%!error id=volren:invalidArgument HenyeyGreenstein(8, -1.01)
%!error <delta function> HenyeyGreenstein(8, 1)
%!error <delta function> HenyeyGreenstein(8, -1)
%!error id=volren:invalidArgument HenyeyGreenstein(1)
%!error id=volren:invalidArgument HenyeyGreenstein(2.5)
%!error id=volren:invalidArgument HenyeyGreenstein('a')
%!error id=volren:invalidArgument HenyeyGreenstein(8, 1i)
%!error id=volren:invalidArgument HenyeyGreenstein()
