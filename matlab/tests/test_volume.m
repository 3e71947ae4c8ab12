% Tests of the Volume class: construction and type rules, version bumps, and every method
% checked against an independent evaluation (Octave's own functions or closed forms).
% Run: test('test_volume') with the toolbox and its MEX file on the path.

%!shared d, z
%! d = reshape(single(1:60), [5 4 3]);
%! z = @(x) reshape(x, 1, 1, []);       % a vector as a 1 x 1 x n volume

%!test
%! v = Volume(d);
%! assert(class(v.Data), 'single');
%! assert(isequal(v.Data, d));
%! assert(v.size(), [5 4 3]);
%! assert(size(v), [5 4 3]);
%! assert(size(v, 2), 4);
%! assert(v.Version, 1);

%!test  % uint8 and uint16 are kept, other numeric types and logical become single
%! assert(class(Volume(uint8(reshape(1:8, [2 2 2]))).Data), 'uint8');
%! assert(class(Volume(uint16(7)).Data), 'uint16');
%! assert(class(Volume(int16(z([-3 4]))).Data), 'single');
%! assert(Volume(int16(z([-3 4]))).Data, single(z([-3 4])));
%! assert(class(Volume(z([0.5 2])).Data), 'single');
%! assert(class(Volume(true(2, 2, 2)).Data), 'single');
%! assert(Volume(logical(z([1 0]))).Data, single(z([1 0])));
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

%!test  % a scalar (the constant) and every 3-D shape are volumes, nz = 1 only for a scalar
%! assert(Volume(5).size(), [1 1 1]);
%! assert(Volume(ones(1, 1, 4)).size(), [1 1 4]);
%! assert(Volume(ones(3, 1, 2)).size(), [3 1 2]);
%! assert(Volume(ones(4, 5, 2)).size(), [4 5 2]);

%!error id=volren:invalidArgument Volume(ones(4, 5))
%!error <Data: a volume must be 3-D \(nx x ny x nz with nz .= 2\) or a scalar .*got a 2-D 4x5 array> Volume(ones(4, 5))
%!error <got a 2-D 1x3 array> Volume([1 2 3])
%!error <got a 2-D 3x1 array> Volume(uint8([1; 2; 3]))
%!error <got a 2-D 4x4 array> Volume(ones(4, 4, 1))   % MATLAB: an nx x ny x 1 array is 2-D
%!error <a volume must be 3-D \(nx x ny x nz\), got 4 dimensions \(2x2x2x2\)> Volume(zeros(2, 2, 2, 2))

%!test  % a 2-D assignment fails at once and leaves Data and Version as they were
%! v = Volume(d);
%! try
%!   v.Data = ones(3, 3);
%!   error('test:noError', 'assigning a 2-D array did not fail');
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%!   assert(~isempty(strfind(err.message, 'Data: a volume must be 3-D')));
%! end
%! assert(isequal(v.Data, d));
%! assert(v.Version, 1);

%!test  % NaN is allowed in Data (the renderer rejects it unless AllowNonFinite)
%! v = Volume(z([NaN 1]));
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
%! x = repmat(single(0:3)', [1 1 2]);    % 4 x 1 x 2, a ramp along x
%! v = Volume(x);
%! v.resize([8 1 2]);
%! % output i (0-based) samples g = (i+0.5)*4/8 - 0.5, clamped to [0, 3]
%! g = min(max(((0:7)' + 0.5) * 0.5 - 0.5, 0), 3);
%! assert(v.Data, repmat(single(g), [1 1 2]), 1e-6);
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
%! w = Volume(uint8(z([0 255])));
%! w.resize([1 1 4]);
%! assert(class(w.Data), 'uint8');
%! assert(double(w.Data(:))', [0 64 191 255]);   % 0, 63.75, 191.25, 255 rounded

%!error id=volren:invalidArgument v = Volume(1); v.resize(0);
%!error id=volren:invalidArgument v = Volume(1); v.resize([1.5 2 2]);
%!error <newsize> v = Volume(ones(4, 4, 4)); v.resize([2 2]);
%!error <the new size \[2 2 1\] would be 2-D> v = Volume(ones(4, 4, 2)); v.resize(0.5);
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
%! [gx, gy, gz] = Volume(single(cat(3, [1 2 4], [1 2 4]))).grad();   % 1 x 3 x 2
%! assert(gx.Data, zeros(1, 3, 2, 'single'));
%! assert(gy.Data, single(cat(3, [1 1.5 2], [1 1.5 2])));
%! assert(gz.Data, zeros(1, 3, 2, 'single'));

%!test  % normalize: [min, max] -> [newMin, newMax], single
%! v = Volume(uint8(z([10 20 30])));
%! v.normalize(0, 1);
%! assert(class(v.Data), 'single');
%! assert(v.Data, single(z([0 0.5 1])), 1e-7);
%! v.normalize(-2, 2);
%! assert(v.Data, single(z([-2 0 2])), 1e-6);

%!test  % normalizing a constant volume gives newMin, never NaN
%! v = Volume(ones(2, 2, 2) * 5);
%! v.normalize(0, 1);
%! assert(v.Data, zeros(2, 2, 2, 'single'));

%!error id=volren:invalidArgument v = Volume(1); v.normalize(0);
%!error id=volren:invalidArgument v = Volume(1); v.normalize(0, NaN);

%!test  % threshold and the Boolean operations return new 0/1 Volumes
%! a = Volume(z([0 1 2 3]));
%! t = a.threshold(1.5);
%! assert(isa(t, 'Volume'));
%! assert(t.Data, single(z([0 0 1 1])));
%! b = Volume(z([1 1 0 0]));
%! assert(union(t, b).Data, single(z([1 1 1 1])));
%! assert(intersect(t, Volume(z([0 0 0 1]))).Data, single(z([0 0 0 1])));
%! assert(subtract(Volume(z([1 1 1 0])), b).Data, single(z([0 0 1 0])));
%! assert(t.union(b).Data, single(z([1 1 1 1])));
%! assert(a.Data, single(z([0 1 2 3])));         % operands unchanged

%!error id=volren:invalidArgument union(Volume(z([1 0])), Volume(z([1 0 1])))
%!error id=volren:invalidArgument intersect(Volume(z([1 0])), z([1 0]))
%!error id=volren:invalidArgument subtract(Volume(1), 5)
%!error id=volren:invalidArgument Volume(1).threshold('a')
