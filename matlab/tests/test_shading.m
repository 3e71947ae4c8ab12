% Shading, Headlight, Ambient, Diffuse, Specular, SpecularExponent (docs/shading.md): closed
% forms computed here (Lambert and Blinn-Phong of a plane facing a headlight), 'none' against
% the render without lights, Channels with their own model, and the argument errors.

%!function r = plane_scene()
%!  % E = 0.5 + 0.5 z along the viewing axis: n faces the eye on the central ray; absorption
%!  % only away from the z faces, so every sample that counts has the exact gradient.
%!  n = 12; nz = 24;
%!  [~, ~, z] = ndgrid(1:n, 1:n, ((1:nz) - 0.5) / nz * 2 - 1);
%!  e = single(0.5 + 0.5 * z);
%!  a = zeros(n, n, nz, 'single');
%!  a(:, :, 4:nz - 3) = 2;
%!  r = VolumeRender('Backend', 'cpu');
%!  % MATLAB arrays are [y x z]; the volume's z is its third dimension
%!  r.VolumeEmission = Volume(e);
%!  r.VolumeAbsorption = Volume(a);
%!  r.FactorEmission = 0;
%!  r.OpacityThreshold = 1;
%!  r.ImageResolution = [1 1];
%!  r.Color = [1 0.5 0.25];
%!endfunction

%!test  % Lambert with a headlight: |n . L| = 1, so each sample is K .* Color
%! r = plane_scene();
%! r.Shading = 'lambert';
%! r.Headlight = [0.8 0.6 0.4];
%! [img, alpha] = r.render();
%! assert(alpha > 0.1);
%! assert(double(squeeze(img(1, 1, :)))' / double(alpha), [0.8 0.3 0.1], 1e-5);

%!test  % Blinn-Phong at the mirror direction: (Ambient + Diffuse) * Color + Specular (white)
%! r = plane_scene();
%! r.Shading = 'blinn_phong';
%! r.Headlight = [1 1 1];
%! r.Ambient = 0.1; r.Diffuse = 0.6; r.Specular = 0.3; r.SpecularExponent = 20;
%! [img, alpha] = r.render();
%! assert(double(squeeze(img(1, 1, :)))' / double(alpha), 0.7 * [1 0.5 0.25] + 0.3, 1e-5);

%!test  % 'none' is the render without lights; a channel keeps its own model
%! d = rand(10, 10, 10, 'single');
%! r = VolumeRender('Backend', 'cpu');
%! r.VolumeEmission = Volume(d);
%! r.VolumeAbsorption = Volume(d);
%! r.ImageResolution = [16 16];
%! plain = r.render();
%! r.VolumeIllumination = Volume(HenyeyGreenstein(8, 0.5));
%! r.LightSources = LightSource([0 0 -5], [1 1 1]);
%! r.Headlight = [1 1 1];
%! r.Shading = 'none';
%! assert(r.render(), plain, 1e-7);
%! r.Shading = 'lambert';
%! lit = r.render();
%! assert(max(abs(lit(:) - plain(:))) > 1e-3);
%! c = VolumeRender('Backend', 'cpu');
%! c.VolumeEmission = Volume(d);
%! c.VolumeAbsorption = Volume(d);
%! c.Shading = 'none';
%! r.Shading = 'none';
%! r.Channels = {c};
%! assert(r.render(), 2 * plain, 1e-6);

%!error <Shading must be one of> r = VolumeRender(); r.Shading = 'phong';
%!error <Headlight must be a finite> r = VolumeRender(); r.Headlight = [1 2];
%!error <Ambient must be .= 0> r = VolumeRender(); r.Ambient = -1;
%!error <Diffuse must be .= 0> r = VolumeRender(); r.Diffuse = -0.5;
%!error <Specular must be .= 0> r = VolumeRender(); r.Specular = -2;
%!error <SpecularExponent must be .= 1> r = VolumeRender(); r.SpecularExponent = 0.5;
