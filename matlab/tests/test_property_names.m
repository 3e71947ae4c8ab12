% Errors name what the user set: the classes' properties (FocalLength, CameraXOffset,
% AllowNonFinite, ...), never the library's scene keys (camera.focal_length, x_offset,
% allow_nonfinite). A bad assignment fails at once with volren:invalidArgument and leaves the
% object as it was; what only render() can tell (image limits, voxel values) names the
% property too, through the MEX file's one table of names (matlab/src/mex_names.cpp).

%!function assert_refused(obj, name, value, pattern)
%!  % obj.(name) = value must fail with volren:invalidArgument, a message matching PATTERN and
%!  % no library key, and leave obj.(name) as it was.
%!  before = obj.(name);
%!  failed = false;
%!  try
%!    obj.(name) = value;
%!  catch err
%!    failed = true;
%!    assert(err.identifier, 'volren:invalidArgument');
%!    assert(~isempty(regexp(err.message, pattern, 'once')), ...
%!           sprintf('%s: "%s" does not match "%s"', name, err.message, pattern));
%!    assert(isempty(regexp(err.message, 'passes\[|camera\.|_offset|focal_length|allow_nonfinite', 'once')), ...
%!           err.message);
%!  end
%!  assert(failed, sprintf('%s: the assignment was accepted', name));
%!  assert(isequal(obj.(name), before), sprintf('%s changed', name));
%!endfunction

%!function r = small_scene(data)
%!  v = Volume(data);
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.ImageResolution = [size(data, 1), size(data, 2)];
%!endfunction

%!test  % camera values: the library's rules, checked when assigned
%! r = VolumeRender();
%! r.FocalLength = 2;
%! r.CameraXOffset = 0.05;
%! assert_refused(r, 'FocalLength', -1, 'FocalLength: must be > 0');
%! assert_refused(r, 'FocalLength', 0, 'FocalLength: must be > 0');
%! assert_refused(r, 'FocalLength', 1e19, 'FocalLength: must be <= 1e18');
%! assert_refused(r, 'FocalLength', 'a', 'FocalLength must be a finite real scalar');
%! assert_refused(r, 'DistanceToObject', Inf, 'DistanceToObject must be a finite real scalar');
%! assert_refused(r, 'DistanceToObject', 1e39, 'DistanceToObject: must be finite');  % float
%! assert_refused(r, 'CameraXOffset', -0.1, 'CameraXOffset: stereo x-offset .* >= 0');
%! assert_refused(r, 'RotationMatrix', [1 0 0; 0 2 0; 0 0 1], 'RotationMatrix: must be orthonormal');
%! assert_refused(r, 'RotationMatrix', ones(2), 'RotationMatrix must be a finite real 3x3');
%! assert(r.FocalLength, 2);
%! assert(r.CameraXOffset, 0.05);
%! assert(r.RotationMatrix, eye(3));

%!test  % the other VolumeRender properties
%! r = VolumeRender();
%! assert_refused(r, 'OpacityThreshold', 1.5, 'OpacityThreshold must be in \(0, 1\]');
%! assert_refused(r, 'ElementSizeUm', [0 1 1], 'ElementSizeUm must be > 0');
%! assert_refused(r, 'AllowNonFinite', 'yes', 'AllowNonFinite must be true or false');
%! assert_refused(r, 'ImageResolution', [1.5 2], 'ImageResolution must be \[width height\]');
%! assert_refused(r, 'Color', [1 NaN 1], 'Color must be a finite real 1x3');
%! assert_refused(r, 'FactorAbsorption', [], 'FactorAbsorption must be a finite real scalar');
%! assert_refused(r, 'MaskFactorEmission', NaN, 'MaskFactorEmission must be');
%! assert_refused(r, 'MaskThreshold', NaN, 'MaskThreshold must be');
%! assert_refused(r, 'VolumeEmission', ones(3), 'VolumeEmission must be a Volume');
%! assert_refused(r, 'VolumeIllumination', HenyeyGreenstein(4), 'VolumeIllumination must be a Volume');
%! assert_refused(r, 'LightSources', 5, 'LightSources must be');
%! assert_refused(r, 'StereoOutput', 'up-down', 'StereoOutput must be');
%! assert_refused(r, 'Backend', 'gpu', 'Backend must be');

%!test  % Volume.Data and LightSource's Position and Color
%! v = Volume(ones(3, 3, 2));
%! assert_refused(v, 'Data', ones(3, 3), 'Data: a volume must be 3-D');
%! assert_refused(v, 'Data', 'abc', 'Data: must be a real numeric');
%! assert(v.Version, 1);
%! l = LightSource([1 2 3], [1 1 1]);
%! assert_refused(l, 'Position', [1 2], 'Position');
%! assert_refused(l, 'Color', [NaN 1 1], 'Color must be finite');

%!test  % render-time checks name the property: NaN voxels and AllowNonFinite
%! d = ones(4, 4, 4);
%! d(2) = NaN;
%! r = small_scene(d);
%! try
%!   r.render();
%!   error('test:noError', 'NaN voxels rendered');
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%!   assert(~isempty(regexp(err.message, ...
%!     'VolumeEmission: has 1 NaN/Inf voxels \(set AllowNonFinite to render anyway\)', 'once')), ...
%!     err.message);
%! end

%!test  % ... the image size limit of the backend (65536 on the CPU)
%! r = small_scene(ones(4, 4, 4));
%! r.ImageResolution = [70000 1];
%! try
%!   r.render();
%!   error('test:noError', 'a 70000-pixel-wide image rendered');
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%!   assert(~isempty(regexp(err.message, 'ImageResolution\(1\): must be in \[1, 65536\], got 70000', 'once')), ...
%!          err.message);
%! end
%! r.ImageResolution = [1 70000];
%! try
%!   r.render();
%!   error('test:noError', 'a 70000-pixel-high image rendered');
%! catch err
%!   assert(~isempty(regexp(err.message, 'ImageResolution\(2\): must be in', 'once')), err.message);
%! end

%!warning <VolumeAbsorption: has 64 negative voxels>  % ... and the warnings
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! r.VolumeAbsorption = Volume(-ones(4, 4, 4));
%! r.render();

%!warning <FactorAbsorption: is negative \(-1>
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = small_scene(ones(4, 4, 4));
%! r.FactorAbsorption = -1;
%! r.render();

%!warning <VolumeRender: no illumination table or no lights>
%! r = small_scene(ones(4, 4, 4));
%! r.render();

%!error <property: must be FocalLength, DistanceToObject, CameraXOffset or RotationMatrix> volren_mex('check', 'Color', [1 1 1])
