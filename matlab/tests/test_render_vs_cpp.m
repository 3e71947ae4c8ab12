% render() equals the C++ renderer on the same scene to 1e-6 relative. The scene is written
% as a SPEC §14 scene file by write_scene_of (which applies the toolbox's [z y x]
% conventions on its own) and rendered by volren_mex('renderScene') -- the C++ API's scene
% path -- and, when the environment names it (VOLREN_CLI, set by ctest), by the command-line
% tool into an .npy file read back with a reader written for the tests.
%
% Scene files give the camera as rotate(a, b, c) angles, which C++ turns into a matrix in
% float while VolumeRender.rotate works in double; the two differ by rounding (about 1e-7),
% enough to move the images by ~1e-6. So these tests set RotationMatrix to the matrix the
% C++ API makes of the same angles (volren_mex('rotation')); rotate() itself is checked
% against its closed form in test_volumerender.

%!function r = two_light_scene()
%!  [i, j, k] = ndgrid(linspace(-1, 1, 24), linspace(-1, 1, 18), linspace(-1, 1, 14));
%!  blob = single(exp(-3 * (i.^2 + (j / 0.8).^2 + (k / 0.7).^2)));
%!  shell = single(abs(sqrt(i.^2 + j.^2 + k.^2) - 0.6) < 0.15);
%!  r = VolumeRender('Backend', 'cpu');
%!  e = Volume(blob + 0.5 * shell);
%!  a = Volume(blob);
%!  a.resize(0.5);                        % absorption at half resolution, as in the paper
%!  r.VolumeEmission = e;
%!  r.VolumeAbsorption = a;
%!  r.VolumeReflection = Volume(0.5 + 0.5 * shell);
%!  r.VolumeIllumination = Volume(HenyeyGreenstein(16, 0.6));
%!  r.LightSources = [LightSource([-4, 3, 2], [1, 0.8, 0.6]), LightSource([5, -2, -1], [0.2, 0.4, 1])];
%!  r.ElementSizeUm = [1.5, 1, 0.8];      % [z y x]: anisotropic, so a wrong order shows
%!  r.FocalLength = 2.5;
%!  r.DistanceToObject = 5;
%!  r.OpacityThreshold = 0.9;
%!  r.Color = [1, 0.9, 0.7];
%!  r.FactorEmission = 2;
%!  r.FactorAbsorption = 3;
%!  r.FactorReflection = 1.5;
%!  r.ImageResolution = [30, 22];
%!endfunction

%!function check_same(mine, theirs)
%!  assert(size(mine), size(theirs));
%!  err = max(abs(double(mine(:)) - double(theirs(:))));
%!  scale = max(abs(double(theirs(:))));
%!  assert(scale > 0);
%!  assert(err <= 1e-6 * scale, sprintf('max difference %g, scale %g', err, scale));
%!endfunction

%!function rgba = cpp_render(r, rotations, xOffset)
%!  if nargin < 3
%!    xOffset = 0;
%!  end
%!  folder = volren_test_dir();
%!  rgba = volren_mex('renderScene', write_scene_of(r, folder, rotations, xOffset));
%!endfunction

%!test  % two lights, HG table, anisotropic spacing, E != A at another resolution, Rf a volume
%! r = two_light_scene();
%! rot = [90, 0, 0; -15, 15, 15; 0, 30, 0];
%! r.RotationMatrix = volren_mex('rotation', rot);
%! [img, alpha] = r.render();
%! rgba = cpp_render(r, rot);
%! check_same(img, rgba(:, :, 1:3));
%! check_same(alpha, rgba(:, :, 4));

%!test  % the same through the command-line tool and its .npy output
%! cli = getenv('VOLREN_CLI');
%! if ~isempty(cli)
%!   r = two_light_scene();
%!   rot = [20, -40, 10];
%!   r.RotationMatrix = volren_mex('rotation', rot);
%!   img = r.render();
%!   folder = volren_test_dir();
%!   scene = write_scene_of(r, folder, rot);
%!   out = fullfile(folder, 'out.npy');
%!   [status, text] = system(sprintf('"%s" render "%s" -o "%s" --backend cpu', cli, scene, out));
%!   assert(status, 0, text);
%!   rgba = read_npy_image(out);
%!   check_same(img, rgba(:, :, 1:3));
%! end

%!test  % the comparison notices a wrong convention: light and spacing orders matter
%! r = two_light_scene();
%! img = r.render();
%! L = r.LightSources;
%! r.LightSources = [LightSource(fliplr(L(1).Position), L(1).Color), ...
%!                   LightSource(fliplr(L(2).Position), L(2).Color)];
%! r.ElementSizeUm = fliplr(r.ElementSizeUm);
%! rgba = cpp_render(r, zeros(0, 3));  % scene written with the flipped values
%! assert(max(abs(img(:) - reshape(rgba(:, :, 1:3), [], 1))) > 1e-3 * max(abs(img(:))));

%!test  % precomputed gradients from Volume.grad
%! r = two_light_scene();
%! [gx, gy, gz] = r.VolumeEmission.grad();
%! r.VolumeGradientX = gx;
%! r.VolumeGradientY = gy;
%! r.VolumeGradientZ = gz;
%! r.RotationMatrix = volren_mex('rotation', [-30, 45, 0]);
%! img = r.render();
%! check_same(img, cpp_render(r, [-30, 45, 0])(:, :, 1:3));
%! r.resetGradientVolumes();
%! assert(max(abs(img(:) - reshape(r.render(), [], 1))) > 0);   % on the fly differs

%!test  % uint8 and uint16 volumes are passed as they are (read as value/255, value/65535)
%! r = two_light_scene();
%! r.VolumeEmission = Volume(uint8(255 * r.VolumeEmission.Data / max(r.VolumeEmission.Data(:))));
%! r.VolumeAbsorption = Volume(uint16(40000 * r.VolumeAbsorption.Data));
%! img = r.render();
%! check_same(img, cpp_render(r, zeros(0, 3))(:, :, 1:3));

%!test  % a mask with factors (the fade of SPEC §13)
%! r = two_light_scene();
%! m = zeros(24, 18, 14);
%! m(:, 10:end, :) = 1;
%! r.VolumeMask = Volume(m);
%! r.MaskFactorEmission = 0.2;
%! r.MaskFactorAbsorption = 0.5;
%! r.MaskFactorReflection = 0;
%! r.RotationMatrix = volren_mex('rotation', [0, 60, 0]);
%! img = r.render();
%! check_same(img, cpp_render(r, [0, 60, 0])(:, :, 1:3));

%!test  % renderSequence frames equal the C++ renderer at each frame's rotation
%! r = two_light_scene();
%! r.RotationMatrix = volren_mex('rotation', [90, 0, 0]);  % exact on both sides
%! seq = r.renderSequence(3, [0, 90, 0]);
%! for k = 1:3
%!   rot = [90, 0, 0; repmat([0, 90, 0], k - 1, 1)];
%!   check_same(seq(:, :, :, k), cpp_render(r, rot)(:, :, 1:3));
%! end
