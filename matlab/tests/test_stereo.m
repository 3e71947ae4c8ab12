% Stereo (SPEC §8): output sizes and where each channel comes from. The expected images are
% made from two mono renders of the C++ API at eye offsets -b and +b and width W + delta
% (scene files with camera.x_offset), cropped and combined here -- independently of the
% toolbox's and the library's stereo code.

%!function r = stereo_scene()
%!  [i, j, k] = ndgrid(linspace(-1, 1, 20), linspace(-1, 1, 16), linspace(-1, 1, 12));
%!  v = Volume(single(exp(-4 * (i.^2 + j.^2 + k.^2))) + single(abs(i - 0.3) < 0.1));
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.VolumeIllumination = Volume(HenyeyGreenstein(8));
%!  r.LightSources = LightSource([-3, 2, 1], [1, 1, 1]);
%!  r.FocalLength = 2.5;
%!  r.ImageResolution = [32, 20];
%!  r.Color = [0.9, 0.6, 1];
%!  r.RotationMatrix = volren_mex('rotation', [10, 30, 0]);
%!endfunction

%!function [left, right] = eyes(r, c)
%!  % Left and right eye as SPEC §8 defines them, from mono renders of the C++ API.
%!  W = r.ImageResolution(1);
%!  b = c / 2;
%!  phi = 2 * atan(1 / r.FocalLength);
%!  delta = round(b * W / (2 * r.FocalLength * tan(phi / 2)));
%!  assert(delta > 0);
%!  res = r.ImageResolution;
%!  r.ImageResolution = [W + delta, res(2)];
%!  L = volren_mex('renderScene', write_scene_of(r, volren_test_dir(), [10, 30, 0], -b));
%!  R = volren_mex('renderScene', write_scene_of(r, volren_test_dir(), [10, 30, 0], b));
%!  r.ImageResolution = res;
%!  left = L(:, delta + 1:delta + W, :);
%!  right = R(:, 1:W, :);
%!endfunction

%!test  % red-cyan anaglyph: W x H, red from the left eye, green and blue from the right
%! r = stereo_scene();
%! r.CameraXOffset = 0.2;
%! r.StereoOutput = StereoRenderMode.RedCyan;
%! [img, alpha] = r.render();
%! assert(size(img), [20 32 3]);
%! [left, right] = eyes(r, 0.2);
%! assert(img(:, :, 1), left(:, :, 1), -1e-6);
%! assert(img(:, :, 2:3), right(:, :, 2:3), -1e-6);
%! assert(alpha, (left(:, :, 4) + right(:, :, 4)) / 2, 1e-6);
%! assert(max(abs(left(:) - right(:))) > 0);     % the eyes do differ

%!test  % side by side: 2W x H, left | right
%! r = stereo_scene();
%! r.CameraXOffset = 0.2;
%! r.StereoOutput = StereoRenderMode.LeftRightHorizontal;
%! img = r.render();
%! assert(size(img), [20 64 3]);
%! [left, right] = eyes(r, 0.2);
%! assert(img(:, 1:32, :), left(:, :, 1:3), -1e-6);
%! assert(img(:, 33:64, :), right(:, :, 1:3), -1e-6);

%!test  % CameraXOffset = 0 is mono
%! r = stereo_scene();
%! img = r.render();
%! assert(size(img), [20 32 3]);
%! rgba = volren_mex('renderScene', write_scene_of(r, volren_test_dir(), [10, 30, 0], 0));
%! assert(img, rgba(:, :, 1:3), -1e-6);

%!test  % stereo sequences have the stereo size per frame
%! r = stereo_scene();
%! r.CameraXOffset = 0.1;
%! r.StereoOutput = StereoRenderMode.LeftRightHorizontal;
%! seq = r.renderSequence(2, [0 10 0]);
%! assert(size(seq), [20 64 3 2]);
