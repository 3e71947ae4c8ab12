% Tests of VolumeRender: every property default and rule, the methods, the conventions of
% the original toolbox (checked on scenes whose answer is known without the renderer), and
% the error and warning identifiers for bad input.

%!function r = small_scene(data)
%!  % An emission-only scene (no lights, no table) of DATA on the CPU backend.
%!  v = Volume(data);
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.ImageResolution = [size(data, 1), size(data, 2)];
%!endfunction

%!test  % property defaults
%! r = VolumeRender();
%! assert(r.FocalLength, 3);
%! assert(r.DistanceToObject, 6);
%! assert(r.OpacityThreshold, 0.95);
%! assert(isa(r.LightSources, 'LightSource') && isempty(r.LightSources));
%! assert(r.Color, [1 1 1]);
%! assert(r.FactorEmission, 1);
%! assert(r.FactorReflection, 1);
%! assert(r.FactorAbsorption, 1);
%! assert(r.CameraXOffset, 0);
%! assert(r.StereoOutput == StereoRenderMode.RedCyan);
%! assert(r.ElementSizeUm, [1 1 1]);
%! assert(r.RotationMatrix, eye(3));
%! assert(r.ImageResolution, [0 0]);
%! assert(r.VolumeEmission, false);
%! assert(r.VolumeAbsorption, false);
%! assert(isa(r.VolumeReflection, 'Volume'));
%! assert(r.VolumeReflection.Data, single(1));
%! assert(r.VolumeGradientX, false);
%! assert(r.VolumeGradientY, false);
%! assert(r.VolumeGradientZ, false);
%! assert(r.VolumeIllumination, false);
%! assert(r.Backend, 'auto');
%! assert(r.VolumeMask, false);
%! assert(r.MaskThreshold, 0.5);
%! assert(r.MaskFactorEmission, 1);
%! assert(r.MaskFactorAbsorption, 1);
%! assert(r.MaskFactorReflection, 1);
%! assert(r.AllowNonFinite, false);

%!test  % each renderer gets its own reflection volume
%! a = VolumeRender();
%! b = VolumeRender();
%! assert(a.VolumeReflection.Id ~= b.VolumeReflection.Id);

%!test  % vectors are stored as rows; 3x1 accepted as in MATLAB's size validation
%! r = VolumeRender();
%! r.ElementSizeUm = [2; 1; 0.5];
%! assert(r.ElementSizeUm, [2 1 0.5]);
%! r.Color = [0; 1; 0];
%! assert(r.Color, [0 1 0]);
%! r.ImageResolution = [40; 30];
%! assert(r.ImageResolution, [40 30]);
%! r.ImageResolution = size(zeros(40, 30, 20), [1 2]);
%! assert(r.ImageResolution, [40 30]);

%!test  % Name, Value pairs in the constructor
%! r = VolumeRender('FocalLength', 4, 'Backend', 'cpu');
%! assert(r.FocalLength, 4);
%! assert(r.Backend, 'cpu');

%!error id=volren:invalidArgument VolumeRender('NoSuchProperty', 1)
%!error id=volren:invalidArgument VolumeRender('FocalLength')
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = 0;
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = -1;
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = 'a';
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = [1 2];
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = NaN;
%!error id=volren:invalidArgument r = VolumeRender(); r.FocalLength = 1 + 2i;
%!error id=volren:invalidArgument r = VolumeRender(); r.DistanceToObject = Inf;
%!error id=volren:invalidArgument r = VolumeRender(); r.OpacityThreshold = 0;
%!error id=volren:invalidArgument r = VolumeRender(); r.OpacityThreshold = 1.5;
%!error id=volren:invalidArgument r = VolumeRender(); r.Color = [1 2];
%!error id=volren:invalidArgument r = VolumeRender(); r.Color = 'red';
%!error id=volren:invalidArgument r = VolumeRender(); r.Color = [1 NaN 1];
%!error id=volren:invalidArgument r = VolumeRender(); r.FactorEmission = [];
%!error id=volren:invalidArgument r = VolumeRender(); r.FactorAbsorption = {1};
%!error id=volren:invalidArgument r = VolumeRender(); r.FactorReflection = NaN;
%!error id=volren:invalidArgument r = VolumeRender(); r.CameraXOffset = 'x';
%!error id=volren:invalidArgument r = VolumeRender(); r.ElementSizeUm = [0 1 1];
%!error id=volren:invalidArgument r = VolumeRender(); r.ElementSizeUm = [1 1];
%!error id=volren:invalidArgument r = VolumeRender(); r.RotationMatrix = ones(2);
%!error id=volren:invalidArgument r = VolumeRender(); r.RotationMatrix = [eye(2) [0; 0]; 0 0 NaN];
%!error id=volren:invalidArgument r = VolumeRender(); r.ImageResolution = [1.5 2];
%!error id=volren:invalidArgument r = VolumeRender(); r.ImageResolution = [-1 2];
%!error id=volren:invalidArgument r = VolumeRender(); r.ImageResolution = [1 2 3];
%!error id=volren:invalidArgument r = VolumeRender(); r.LightSources = 5;
%!error id=volren:invalidArgument r = VolumeRender(); r.LightSources = {LightSource([1 2 3], [1 1 1])};
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeEmission = ones(3);
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeAbsorption = 'v';
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeReflection = false;
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeGradientX = 1;
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeIllumination = HenyeyGreenstein(4);
%!error id=volren:invalidArgument r = VolumeRender(); r.VolumeMask = true;
%!error id=volren:invalidArgument r = VolumeRender(); r.Backend = 'gpu';
%!error id=volren:invalidArgument r = VolumeRender(); r.Backend = 1;
%!error id=volren:invalidArgument r = VolumeRender(); r.AllowNonFinite = 'yes';
%!error id=volren:invalidArgument r = VolumeRender(); r.MaskThreshold = NaN;

%!test  % rotate: R = R * Rx(a) * Ry(b) * Rz(c), degrees
%! r = VolumeRender();
%! r.rotate(90, 0, 0);
%! assert(r.RotationMatrix, [1 0 0; 0 0 -1; 0 1 0], 1e-12);
%! a = 30; b = -20; c = 10;
%! Rx = [1 0 0; 0 cosd(a) -sind(a); 0 sind(a) cosd(a)];
%! Ry = [cosd(b) 0 sind(b); 0 1 0; -sind(b) 0 cosd(b)];
%! Rz = [cosd(c) -sind(c) 0; sind(c) cosd(c) 0; 0 0 1];
%! r.rotate(a, b, c);
%! assert(r.RotationMatrix, [1 0 0; 0 0 -1; 0 1 0] * Rx * Ry * Rz, 1e-12);

%!error id=volren:invalidArgument r = VolumeRender(); r.rotate(1, 2);
%!error id=volren:invalidArgument r = VolumeRender(); r.rotate(1, 2, 'c');
%!error id=volren:invalidArgument r = VolumeRender(); r.rotate(1, NaN, 3);

%!test  % render: H x W x 3 single; alpha H x W
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = zeros(12, 8, 6, 'single');
%! d(4:9, 3:6, 2:5) = 1;
%! r = small_scene(d);
%! [img, alpha] = r.render();
%! assert(class(img), 'single');
%! assert(size(img), [8 12 3]);
%! assert(size(alpha), [8 12]);
%! assert(max(img(:)) > 0);
%! assert(all(isfinite(img(:))));
%! assert(all(alpha(:) >= 0 & alpha(:) <= 1));

%!test  % image(row, col, :) is pixel (col-1, row-1): columns grow along camera x, rows along y
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = zeros(16, 16, 16, 'single');
%! d(13:16, :, :) = 1;                 % slab at high x
%! r = small_scene(d);
%! img = r.render();
%! col = squeeze(sum(sum(img, 1), 3));  % brightness per column
%! assert(sum(col(9:16)) > 100 * sum(col(1:8)));
%! d = zeros(16, 16, 16, 'single');
%! d(:, 13:16, :) = 1;                 % slab at high y
%! r = small_scene(d);
%! img = r.render();
%! row = squeeze(sum(sum(img, 2), 3));
%! assert(sum(row(9:16)) > 100 * sum(row(1:8)));

%!test  % ElementSizeUm is [z y x]: x spacing 3 makes the box 1/3 as tall (b = (1, ny/(3nx), nz/(3nx)))
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = ones(12, 12, 12, 'single');
%! r = small_scene(d);
%! r.ImageResolution = [60 60];
%! r.ElementSizeUm = [1 1 3];
%! [~, alpha] = r.render();
%! hit = any(alpha > 0, 2);          % rows that meet the box
%! % the box spans |y| <= 1/3; at the far face (z = 1/3) that is |v| <= (1/3) f / (d + 1/3)... the
%! % silhouette is at most the front face's projection: |v| <= (1/3) * 3 / (6 - 1/3) = 0.176
%! v = (2 * ((0:59)' + 0.5) / 60 - 1);
%! assert(all(~hit(abs(v) > 0.18)));
%! assert(any(hit));
%! r.ElementSizeUm = [3 1 1];          % z spacing 3 instead: a deep box, full height rows hit
%! [~, alpha] = r.render();
%! hit = any(alpha > 0, 2);
%! assert(any(hit(abs(v) > 0.18)));

%!test  % renderSequence equals rendering frame by frame with rotate in between
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = rand(10, 8, 6, 'single');
%! r = small_scene(d);
%! r.rotate(10, 0, 0);
%! start = r.RotationMatrix;
%! seq = r.renderSequence(3, [0 20 0]);
%! assert(size(seq), [8 10 3 3]);
%! after = r.RotationMatrix;
%! r.RotationMatrix = start;
%! for k = 1:3
%!   assert(seq(:, :, :, k), r.render());
%!   r.rotate(0, 20, 0);
%! end
%! assert(after, r.RotationMatrix, 1e-12);

%!test  % per-frame factors in renderSequence equal setting the property per frame
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = rand(10, 8, 6, 'single');
%! r = small_scene(d);
%! f = [1 0.5 0.25];
%! seq = r.renderSequence(3, [0 0 0], 'FactorEmission', f);
%! for k = 1:3
%!   r.FactorEmission = f(k);
%!   assert(seq(:, :, :, k), r.render());
%! end

%!error id=volren:invalidArgument r = VolumeRender(); r.renderSequence(0, [0 1 0]);
%!error id=volren:invalidArgument r = VolumeRender(); r.renderSequence(2, [0 1]);
%!error id=volren:invalidArgument r = VolumeRender(); r.renderSequence(2, [0 1 0], 'FactorEmission', [1 2 3]);
%!error id=volren:invalidArgument r = VolumeRender(); r.renderSequence(2, [0 1 0], 'Bogus', 1);

%!test  % masks: a mask covering everything with factor f equals FactorEmission = f; an empty one changes nothing
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = rand(10, 8, 6, 'single');
%! r = small_scene(d);
%! plain = r.render();
%! r.VolumeMask = Volume(ones(10, 8, 6));
%! r.MaskFactorEmission = 0.5;
%! masked = r.render();
%! r.VolumeMask = false;
%! r.FactorEmission = 0.5;
%! assert(masked, r.render(), -1e-6);
%! r.FactorEmission = 1;
%! r.VolumeMask = Volume(zeros(10, 8, 6));
%! assert(r.render(), plain, -1e-6);

%!test  % a mask that halves x dims only the x > 0 half of the image
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = ones(16, 16, 16, 'single') * 0.5;
%! r = small_scene(d);
%! plain = r.render();
%! m = zeros(16, 16, 16);
%! m(9:16, :, :) = 1;
%! r.VolumeMask = Volume(m);
%! r.MaskFactorEmission = 0;
%! r.MaskFactorAbsorption = 0;
%! img = r.render();
%! assert(img(:, 1:5, :), plain(:, 1:5, :), -1e-6);
%! assert(all(all(all(img(:, 12:16, :) < 1e-6))));

%!error id=volren:invalidArgument r = VolumeRender(); r.ImageResolution = [4 4]; r.render();
%!error <VolumeAbsorption> r = VolumeRender(); r.ImageResolution = [4 4]; r.VolumeEmission = Volume(ones(4, 4, 4)); r.render();
%!error id=volren:invalidArgument r = VolumeRender(); r.ImageResolution = [4 4]; r.VolumeAbsorption = Volume(ones(4, 4, 4)); r.render();
%!error <ImageResolution> r = VolumeRender(); v = Volume(ones(4, 4, 4)); r.VolumeEmission = v; r.VolumeAbsorption = v; r.render();
%!error <missing: VolumeGradientZ> r = VolumeRender(); v = Volume(ones(4, 4, 4)); r.VolumeEmission = v; r.VolumeAbsorption = v; r.ImageResolution = [4 4]; r.VolumeGradientX = v; r.VolumeGradientY = v; r.render();
%!error id=volren:invalidArgument r = VolumeRender(); v = Volume(ones(4, 4, 4)); r.VolumeEmission = v; r.VolumeAbsorption = v; r.ImageResolution = [4 4]; r.VolumeGradientY = v; r.render();

%!error id=volren:invalidArgument  % NaN voxels are an error by default (SPEC §12)
%! d = ones(4, 4, 4);
%! d(2) = NaN;
%! r = small_scene(d);
%! r.render();

%!warning id=volren:nonfiniteVoxels  % ... and a warning with AllowNonFinite
%! d = ones(4, 4, 4);
%! d(2) = Inf;
%! r = small_scene(d);
%! r.AllowNonFinite = true;
%! warning('off', 'volren:noReflectedLight', 'local');
%! warning('off', 'volren:nonfinitePixels', 'local');
%! r.render();

%!test  % the pixels of rays through such voxels are 0, with a warning, never NaN or Inf
%! d = ones(4, 4, 4);
%! d(2) = Inf;
%! r = small_scene(d);
%! r.AllowNonFinite = true;
%! warning('off', 'volren:noReflectedLight', 'local');
%! warning('off', 'volren:nonfiniteVoxels', 'local');
%! lastwarn('');
%! img = r.render();
%! [~, id] = lastwarn();
%! assert(id, 'volren:nonfinitePixels');
%! assert(all(isfinite(img(:))));

%!warning id=volren:negativeAbsorption
%! warning('off', 'volren:noReflectedLight', 'local');
%! d = ones(4, 4, 4);
%! a = Volume(-d);
%! r = small_scene(d);
%! r.VolumeAbsorption = a;
%! r.render();

%!warning id=volren:negativeAbsorption
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! r.FactorAbsorption = -1;
%! r.render();

%!warning id=volren:noReflectedLight
%! r = small_scene(ones(4, 4, 4));
%! r.render();

%!error <RotationMatrix: must be orthonormal>  % a rotation that is not orthonormal, when assigned
%! r = small_scene(ones(4, 4, 4));
%! r.RotationMatrix = [1 0 0; 0 2 0; 0 0 1];

%!test  % a failed render leaves the renderer usable
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! good = r.render();
%! r.VolumeEmission.Data(2) = NaN;
%! try
%!   r.render();
%!   error('expected a failure');
%! catch e
%!   assert(e.identifier, 'volren:invalidArgument');
%! end
%! r.VolumeEmission.Data(2) = 1;
%! assert(r.render(), good);

%!test  % Backend 'cuda' without a CUDA device is volren:unsupported
%! b = volren_mex('backends');
%! if ~b.cuda
%!   r = small_scene(ones(4, 4, 4));
%!   r.Backend = 'cuda';
%!   try
%!     r.render();
%!     error('expected a failure');
%!   catch e
%!     assert(e.identifier, 'volren:unsupported');
%!   end
%!   r.Backend = 'cpu';                 % switching back makes a working renderer again
%!   warning('off', 'volren:noReflectedLight', 'local');
%!   assert(size(r.render()), [4 4 3]);
%! end

%!test  % memInfo returns the counters; without an output it prints them
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! r.render();
%! s = r.memInfo();
%! for f = {'backend', 'device', 'uploadCount', 'uploadBytes', 'residentBytes', 'bufferBytes', ...
%!          'deviceFreeBytes', 'deviceTotalBytes', 'volumeUpdates', 'frames', 'borrows', ...
%!          'marks', 'cachedVolumes', 'volumes'}
%!   assert(isfield(s, f{1}), f{1});
%! end
%! assert(s.backend, 'cpu');
%! assert(s.frames, 1);
%! assert(s.volumeUpdates, 2);          % E = A (one volume) and the reflection volume
%! text = evalc('r.memInfo()');
%! assert(~isempty(strfind(text, 'cpu backend')));
%! r.memClear();
%! assert(size(r.render()), [4 4 3]);   % usable after memClear

%!test  % syncVolumes validates and syncs; the next render finds nothing new
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! r.syncVolumes();
%! s = r.memInfo();
%! assert(s.volumeUpdates, 2);
%! r.render();
%! s = r.memInfo();
%! assert(s.volumeUpdates, 2);

%!test  % resetGradientVolumes
%! r = VolumeRender();
%! v = Volume(1);
%! r.VolumeGradientX = v; r.VolumeGradientY = v; r.VolumeGradientZ = v;
%! r.resetGradientVolumes();
%! assert(r.VolumeGradientX, false);
%! assert(r.VolumeGradientY, false);
%! assert(r.VolumeGradientZ, false);

%!test  % delete frees the MEX renderer; deleting twice (Octave runs it again on clear) is harmless
%! warning('off', 'volren:noReflectedLight', 'local');
%! before = volren_mex('state');
%! r = small_scene(ones(4, 4, 4));
%! r.render();
%! during = volren_mex('state');
%! assert(during.renderers, before.renderers + 1);
%! delete(r);
%! delete(r);
%! after = volren_mex('state');
%! assert(after.renderers, before.renderers);
