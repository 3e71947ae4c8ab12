% The MEX boundary: bad input never crashes Octave and always raises a volren:* error; stale
% or made-up handles are errors; inputs are never written to.

%!error id=volren:invalidArgument volren_mex()
%!error id=volren:invalidArgument volren_mex(5)
%!error <unknown command> volren_mex('noSuchCommand')
%!error id=volren:invalidArgument volren_mex('memInfo')
%!error id=volren:invalidArgument volren_mex('memInfo', 5)
%!error <not a live renderer> volren_mex('memInfo', uint64(12345))
%!error <not a live renderer> volren_mex('render', uint64(1), struct(), uint64([]), [])
%!error id=volren:invalidArgument volren_mex('new', 'gpu')
%!error id=volren:invalidArgument volren_mex('new', 'cpu', -1)
%!error <threads: must be in \[0, > volren_mex('new', 'cpu', 100000)
%!error id=volren:invalidArgument volren_mex('resize', single(ones(2, 2, 2)), [0 1 1])
%!error id=volren:invalidArgument volren_mex('resize', ones(2, 2, 2), [1 1 1])
%!error id=volren:invalidArgument volren_mex('grad', {1})
%!error id=volren:invalidArgument volren_mex('grad', single(ones(2, 2, 2, 2)))
%!error id=volren:invalidArgument volren_mex('hg', 1, 0.8)
%!error id=volren:invalidArgument volren_mex('hg', 8, 0.8, 'other')
%!error id=volren:invalidArgument volren_mex('movieAdd', uint64(7), rand(4, 4, 3))
%!error id=volren:invalidArgument volren_mex('phantom', [0 1 1])
%!error id=volren:invalidArgument volren_mex('newId', 1)
%!error id=volren:invalidArgument [a, b] = volren_mex('newId')

%!test  % a render call with every kind of bad argument: errors, then the renderer still works
%! h = volren_mex('new', 'cpu');
%! d = single(rand(4, 4, 4));
%! good = struct('width', 4, 'height', 4, 'focalLength', 3, 'distance', 6, 'xOffset', 0, ...
%!               'stereo', 'anaglyph', 'rotations', eye(3), 'factors', [1 1 1], ...
%!               'maskFactors', [1 1 1], 'maskThreshold', 0.5, 'color', [1 1 1], ...
%!               'opacityThreshold', 0.95, 'elementSize', [1 1 1], 'lights', zeros(0, 6), ...
%!               'allowNonFinite', 0, 'step', 0, 'emission', 1, 'absorption', 1, ...
%!               'reflection', 0, 'gradientX', 0, 'gradientY', 0, 'gradientZ', 0, ...
%!               'illumination', 0, 'mask', 0);
%! warning('off', 'volren:noReflectedLight', 'local');
%! id = volren_mex('newId');
%! ref = volren_mex('render', h, good, id, 1, d);
%! bad = {{'width', 0}, {'width', 2.5}, {'height', 'x'}, {'focalLength', NaN}, ...
%!        {'focalLength', -1}, {'rotations', ones(2)}, {'rotations', [2 0 0; 0 1 0; 0 0 1]}, ...
%!        {'factors', [1 1]}, {'color', [1 1]}, {'opacityThreshold', 2}, ...
%!        {'elementSize', [0 1 1]}, {'lights', ones(2, 5)}, {'emission', 2}, {'emission', 0}, ...
%!        {'absorption', -1}, {'stereo', 'none'}, {'mask', 1.5}, {'gradientX', 1}, ...
%!        {'width', 1e9}, {'step', -1}};
%! for k = 1:numel(bad)
%!   cfg = good;
%!   cfg.(bad{k}{1}) = bad{k}{2};
%!   try
%!     volren_mex('render', h, cfg, id, 1, d);
%!     error('test:noError', 'no error for %s', bad{k}{1});
%!   catch e
%!     assert(strncmp(e.identifier, 'volren:', 7), sprintf('%s: %s', bad{k}{1}, e.identifier));
%!   end
%! end
%! cfg = rmfield(good, 'color');
%! try
%!   volren_mex('render', h, cfg, id, 1, d);
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:invalidArgument');
%! end
%! for data = {double(d), {d}, complex(d, d), single([]), 'text'}
%!   try
%!     volren_mex('render', h, good, volren_mex('newId'), 1, data{1});
%!     error('test:noError', 'no error');
%!   catch e
%!     assert(strncmp(e.identifier, 'volren:', 7), e.identifier);
%!   end
%! end
%! try
%!   volren_mex('render', h, good, id, 1);            % data missing
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:invalidArgument');
%! end
%! assert(volren_mex('render', h, good, id, 1, d), ref);
%! volren_mex('delete', h);

%!test  % inputs are never written to
%! d = single(rand(6, 5, 4));
%! keep = d;
%! [gx, gy, gz] = volren_mex('grad', d);
%! e = volren_mex('resize', d, [3 3 3]);
%! assert(d, keep);
%! v = Volume(d);
%! r = VolumeRender('Backend', 'cpu');
%! r.VolumeEmission = v; r.VolumeAbsorption = v; r.ImageResolution = [6 5];
%! warning('off', 'volren:noReflectedLight', 'local');
%! r.render();
%! assert(d, keep);
%! assert(v.Data, keep);

%!test  % error identifiers name the category: io for files
%! try
%!   volren_mex('h5read', '/nonexistent/file.h5', '/x');
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:io');
%!   assert(~isempty(strfind(e.message, 'file.h5')));
%! end

%!test  % uint16 arrays render in stored units; cfg.windows maps them (SPEC §1)
%! h = volren_mex('new', 'cpu');
%! cfg = struct('width', 6, 'height', 5, 'focalLength', 3, 'distance', 6, 'xOffset', 0, ...
%!              'stereo', 'anaglyph', 'rotations', eye(3), 'factors', [1 1 1], ...
%!              'maskFactors', [1 1 1], 'maskThreshold', 0.5, 'color', [1 1 1], ...
%!              'opacityThreshold', 0.95, 'elementSize', [1 1 1], 'lights', zeros(0, 6), ...
%!              'allowNonFinite', 0, 'step', 0, 'emission', 1, 'absorption', 1, ...
%!              'reflection', 0, 'gradientX', 0, 'gradientY', 0, 'gradientZ', 0, ...
%!              'illumination', 0, 'mask', 0);
%! warning('off', 'volren:noReflectedLight', 'local');
%! u = uint16(3000 * ones(4, 4, 4));
%! half = single(0.5 * ones(4, 4, 4));
%! stored = single(3000 * ones(4, 4, 4));
%! iu = volren_mex('newId'); ih = volren_mex('newId'); is = volren_mex('newId');
%! assert(volren_mex('render', h, cfg, iu, 1, u), volren_mex('render', h, cfg, is, 1, stored), 1e-6);
%! w = cfg; w.windows = {[1000 5000]};
%! assert(volren_mex('render', h, w, iu, 1, u), volren_mex('render', h, cfg, ih, 1, half), 1e-6);
%! w.windows = {'auto'};
%! volren_mex('render', h, w, iu, 1, u);
%! for bad = {{[5 1]}, {'none'}, {[1 2 3]}, {}}
%!   w.windows = bad{1};
%!   try
%!     volren_mex('render', h, w, iu, 1, u);
%!     error('test:noError', 'no error');
%!   catch e
%!     assert(e.identifier, 'volren:invalidArgument');
%!   end
%! end
%! g = cfg; g.gradient = 'on_the_fly_original';
%! volren_mex('render', h, g, iu, 1, u);
%! g.gradient = 'sideways';
%! try
%!   volren_mex('render', h, g, iu, 1, u);
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:invalidArgument');
%! end
%! volren_mex('delete', h);

%!test  % grad: unit spacing by default (the toolbox's Volume.grad), world units with elementSize
%! [x, y, z] = ndgrid(0:5, 0:3, 0:2);
%! d = single(2 * x + 3 * y - z);                     % per voxel: 2, 3, -1
%! [gx, gy, gz] = volren_mex('grad', d);
%! assert(gx, 2 * ones(size(d), 'single'));
%! assert(gy, 3 * ones(size(d), 'single'));
%! assert(gz, -ones(size(d), 'single'));
%! s = [1 2 0.5];
%! len = 2 * s / (s(1) * 6);                           % a voxel's world length per axis
%! [wx, wy, wz] = volren_mex('grad', d, s);
%! assert(wx, single(2 / len(1)) * ones(size(d), 'single'), 1e-5);
%! assert(wy, single(3 / len(2)) * ones(size(d), 'single'), 1e-5);
%! assert(wz, single(-1 / len(3)) * ones(size(d), 'single'), 1e-5);
