% Tests of the Volume class: construction and type rules, version bumps, and every method
% checked against an independent evaluation (Octave's own functions or closed forms).
% Run: test('test_volume') with the toolbox and its MEX file on the path.

%!shared d
%! d = reshape(single(1:60), [5 4 3]);

%!test
%! v = Volume(d);
%! assert(class(v.Data), 'single');
%! assert(isequal(v.Data, d));
%! assert(v.size(), [5 4 3]);
%! assert(size(v), [5 4 3]);
%! assert(size(v, 2), 4);
%! assert(v.Version, 1);

%!test  % uint8 and uint16 are kept, other numeric types and logical become single
%! assert(class(Volume(uint8([1 2; 3 4])).Data), 'uint8');
%! assert(class(Volume(uint16(7)).Data), 'uint16');
%! assert(class(Volume(int16([-3 4])).Data), 'single');
%! assert(Volume(int16([-3 4])).Data, single([-3 4]));
%! assert(class(Volume([0.5 2]).Data), 'single');
%! assert(class(Volume(true(2, 2, 2)).Data), 'single');
%! assert(Volume(logical([1 0])).Data, single([1 0]));
%! assert(class(Volume(uint32(5)).Data), 'single');

%!test  % Volume(1) is the constant used as the default reflection volume
%! v = Volume(1);
%! assert(v.size(), [1 1 1]);
%! assert(v.Data, single(1));

%!error id=volren:invalidArgument Volume()
%!error id=volren:invalidArgument Volume('abc')
%!error id=volren:invalidArgument Volume({1, 2})
%!error id=volren:invalidArgument Volume(struct('a', 1))
%!error id=volren:invalidArgument Volume([1+2i, 3])
%!error id=volren:invalidArgument Volume([])
%!error id=volren:invalidArgument Volume(zeros(2, 2, 2, 2))
%!error id=volren:invalidArgument Volume(sparse([1 0; 0 1]))
%!error id=volren:invalidArgument Volume(Volume(1))
%!error id=volren:invalidArgument v = Volume(1); v.Data = 'text';
%!error id=volren:invalidArgument v = Volume(1); v.Data = [1i 2];

%!test  % NaN is allowed in Data (the renderer rejects it unless AllowNonFinite)
%! v = Volume([NaN 1]);
%! assert(isnan(v.Data(1)));

%!test  % every assignment bumps the version, whole or indexed
%! v = Volume(d);
%! v.Data = d * 2;
%! assert(v.Version, 2);
%! v.Data(2, 2, 2) = 0;
%! assert(v.Version, 3);
%! assert(v.Data(2, 2, 2), single(0));
%! v.Data(v.Data > 100) = 1;
%! assert(v.Version, 4);
%! assert(max(v.Data(:)), single(100));
%! v.Data(1:end, 3:end, 1:end) = 7;
%! assert(v.Version, 5);
%! assert(all(all(all(v.Data(:, 3:4, :) == 7))));

%!test  % identities are distinct, and stable
%! a = Volume(1);
%! b = Volume(1);
%! assert(a.Id ~= b.Id);
%! id = a.Id;
%! a.Data = 2;
%! assert(a.Id, id);

%!test  % a Volume is a handle: all references see a change
%! a = Volume(d);
%! b = a;
%! b.Data(1) = -5;
%! assert(a.Data(1), single(-5));
%! assert(a.Version, 2);

%!test  % mip = max over z of the data permuted [2 1 3]: an ny x nx image
%! v = Volume(d);
%! m = v.mip();
%! assert(size(m), [4 5]);
%! expected = zeros(4, 5, 'single');
%! for i = 1:5
%!   for j = 1:4
%!     expected(j, i) = max(d(i, j, :));
%!   end
%! end
%! assert(m, expected);

%!test  % mean, max, min over all samples
%! v = Volume(d);
%! assert(v.mean(), 30.5, 1e-12);
%! assert(v.max(), single(60));
%! assert(v.min(), single(1));
%! assert(mean(v), 30.5, 1e-12);

%!test  % pad: every dimension by p on both sides, with the value
%! v = Volume(d);
%! v.pad(2, 9);
%! assert(v.size(), [9 8 7]);
%! assert(v.Data(3:7, 3:6, 3:5), d);
%! assert(v.Data(1, 1, 1), single(9));
%! assert(v.Data(9, 8, 7), single(9));
%! assert(sum(v.Data(:) == 9), 9 * 8 * 7 - 60 + sum(d(:) == 9));
%! assert(v.Version, 2);
%! w = Volume(uint8(ones(2, 2, 2)));
%! w.pad(1);
%! assert(class(w.Data), 'uint8');
%! assert(w.size(), [4 4 4]);
%! assert(sum(w.Data(:)), 8);

%!error id=volren:invalidArgument v = Volume(1); v.pad(-1, 0);
%!error id=volren:invalidArgument v = Volume(1); v.pad(1.5, 0);
%!error id=volren:invalidArgument v = Volume(1); v.pad(1, 'x');

%!test  % resize: cell-centred trilinear with clamp (SPEC §2), per axis in closed form
%! x = single(0:3)';                      % 4 x 1 x 1, a ramp along x
%! v = Volume(x);
%! v.resize([8 1 1]);
%! % output i (0-based) samples g = (i+0.5)*4/8 - 0.5, clamped to [0, 3]
%! g = min(max(((0:7)' + 0.5) * 0.5 - 0.5, 0), 3);
%! assert(v.Data, single(g), 1e-6);
%! assert(v.Version, 2);

%!test  % resize by a scale: round(size * s); a linear function is reproduced inside
%! [i, j, k] = ndgrid(0:9, 0:7, 0:5);
%! f = single(2 * i + 3 * j - k);
%! v = Volume(f);
%! v.resize(0.5);
%! assert(v.size(), [5 4 3]);
%! % centres of the 5x4x3 grid in input voxel coordinates: (o + 0.5) * 2 - 0.5
%! [a, b, c] = ndgrid(((0:4) + 0.5) * 2 - 0.5, ((0:3) + 0.5) * 2 - 0.5, ((0:2) + 0.5) * 2 - 0.5);
%! assert(v.Data, single(2 * a + 3 * b - c), 1e-5);

%!test  % resize to the same size is the identity; uint8 stays uint8 (rounded)
%! v = Volume(d);
%! v.resize([5 4 3]);
%! assert(v.Data, d, 1e-6);
%! w = Volume(uint8([0 255]));
%! w.resize([1 4 1]);
%! assert(class(w.Data), 'uint8');
%! assert(double(w.Data(:))', [0 64 191 255]);   % 0, 63.75, 191.25, 255 rounded

%!error id=volren:invalidArgument v = Volume(1); v.resize(0);
%!error id=volren:invalidArgument v = Volume(1); v.resize([1.5 2 2]);
%!test
%! v = Volume(ones(4, 4));
%! v.resize([2 2]);
%! assert(v.size(), [2 2 1]);
%!error <newsize> v = Volume(1); v.resize([2 2 2 2]);
%!error id=volren:invalidArgument v = Volume(1); v.resize(-1);
%!error id=volren:invalidArgument v = Volume(1); v.resize('a');

%!test  % grad: central differences like MATLAB's gradient, gx along dimension 1
%! f = rand(6, 5, 4, 'single');
%! v = Volume(f);
%! [gx, gy, gz] = v.grad();
%! [ry, rx, rz] = gradient(double(f));    % gradient's first output runs along columns
%! assert(isa(gx, 'Volume') && isa(gy, 'Volume') && isa(gz, 'Volume'));
%! assert(double(gx.Data), rx, 1e-6);
%! assert(double(gy.Data), ry, 1e-6);
%! assert(double(gz.Data), rz, 1e-6);

%!test  % grad(newsize) resizes the gradient volumes
%! [gx, gy, gz] = Volume(rand(6, 6, 6)).grad([3 3 3]);
%! assert(gx.size(), [3 3 3]);
%! assert(gy.size(), [3 3 3]);
%! assert(gz.size(), [3 3 3]);

%!test  % grad of a singleton dimension is zero
%! [gx, gy, gz] = Volume(single([1 2 4])).grad();   % 1 x 3
%! assert(gx.Data, single([0 0 0]));
%! assert(gy.Data, single([1 1.5 2]));
%! assert(gz.Data, single([0 0 0]));

%!test  % normalize: [min, max] -> [newMin, newMax], single
%! v = Volume(uint8([10 20 30]));
%! v.normalize(0, 1);
%! assert(class(v.Data), 'single');
%! assert(v.Data, single([0 0.5 1]), 1e-7);
%! v.normalize(-2, 2);
%! assert(v.Data, single([-2 0 2]), 1e-6);

%!test  % normalizing a constant volume gives newMin, never NaN
%! v = Volume(ones(2, 2, 2) * 5);
%! v.normalize(0, 1);
%! assert(v.Data, zeros(2, 2, 2, 'single'));

%!error id=volren:invalidArgument v = Volume(1); v.normalize(0);
%!error id=volren:invalidArgument v = Volume(1); v.normalize(0, NaN);

%!test  % threshold and the Boolean operations return new 0/1 Volumes
%! a = Volume([0 1 2 3]);
%! t = a.threshold(1.5);
%! assert(isa(t, 'Volume'));
%! assert(t.Data, single([0 0 1 1]));
%! b = Volume([1 1 0 0]);
%! assert(union(t, b).Data, single([1 1 1 1]));
%! assert(intersect(t, Volume([0 0 0 1])).Data, single([0 0 0 1]));
%! assert(subtract(Volume([1 1 1 0]), b).Data, single([0 0 1 0]));
%! assert(t.union(b).Data, single([1 1 1 1]));
%! assert(a.Data, single([0 1 2 3]));            % operands unchanged

%!error id=volren:invalidArgument union(Volume([1 0]), Volume([1 0 1]))
%!error id=volren:invalidArgument intersect(Volume([1 0]), [1 0])
%!error id=volren:invalidArgument subtract(Volume(1), 5)
%!error id=volren:invalidArgument Volume(1).threshold('a')
