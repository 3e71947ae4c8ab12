% The host-memory limit (VOLREN_MAX_MEMORY) counts what the MEX file hands back while it is made:
% a render's output arrays next to the renderer's image, h5read's copy of the volume it read.
% The limit is read when the MEX file first checks a size, so the first block sets it.

%!test  % a render whose image fits the limit but image and output arrays together do not
%! setenv('VOLREN_MAX_MEMORY', '1536K');
%! h = volren_mex('new', 'cpu');
%! cfg = struct('width', 256, 'height', 256, 'focalLength', 3, 'distance', 6, 'xOffset', 0, ...
%!              'stereo', 'anaglyph', 'rotations', eye(3), 'factors', [1 1 1], ...
%!              'maskFactors', [1 1 1], 'maskThreshold', 0.5, 'color', [1 1 1], ...
%!              'opacityThreshold', 0.95, 'elementSize', [1 1 1], 'lights', zeros(0, 6), ...
%!              'allowNonFinite', 0, 'step', 0, 'emission', 1, 'absorption', 1, ...
%!              'reflection', 0, 'gradientX', 0, 'gradientY', 0, 'gradientZ', 0, ...
%!              'illumination', 0, 'mask', 0);
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = single(rand(4, 4, 4));
%! id = volren_mex('newId');
%! % 256 x 256: the image is 1 MiB, the RGB and alpha arrays another 1 MiB.
%! try
%!   [rgb, alpha] = volren_mex('render', h, cfg, id, 1, d);
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:outOfHostMemory');
%!   assert(~isempty(strfind(e.message, 'width x height')), e.message);
%! end
%! cfg.width = 128;
%! cfg.height = 128;
%! [rgb, alpha] = volren_mex('render', h, cfg, id, 1, d);
%! assert(size(rgb), [128 128 3]);
%! assert(size(alpha), [128 128]);
%! volren_mex('delete', h);

%!test  % h5read: the volume read and its copy in the returned array exist together
%! file = [tempname() '.h5'];
%! cleanup = onCleanup(@() delete(file));
%! volren_mex('h5write', file, '/big', zeros(128, 128, 64, 'uint8'));    % 1 MiB
%! volren_mex('h5write', file, '/small', zeros(128, 128, 32, 'uint8'));  % 512 KiB
%! try
%!   volren_mex('h5read', file, '/big');
%!   error('test:noError', 'no error');
%! catch e
%!   assert(e.identifier, 'volren:outOfHostMemory');
%! end
%! assert(size(volren_mex('h5read', file, '/small')), [128 128 32]);
