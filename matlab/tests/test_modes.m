% RenderingStyle, IsosurfaceValue and Attenuation (docs/modes.md): each style against values
% computed here from the data (the MIP of a volume whose maximum is known, the average of a
% uniform volume, the isosurface's silhouette), and the argument errors.

%!function r = scene_of(data)
%!  v = Volume(data);
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.ImageResolution = [21 21];
%!endfunction

%!test  % MIP: the ray through the centre crosses the 3x3x3 core holding the maximum 3
%! d = zeros(15, 15, 15, 'single');
%! d(7:9, 7:9, 7:9) = 3;
%! d(2, 2, 2) = 1;
%! r = scene_of(d);
%! r.Color = [1 0.5 0.25];
%! r.RenderingStyle = 'MaximumIntensityProjection';
%! img = r.render();
%! assert(double(squeeze(img(11, 11, :)))', [3 1.5 0.75], 1e-6);
%! assert(max(double(img(:))) <= 3 + 1e-6);

%!test  % average and minimum of a uniform volume are its value; FactorEmission scales it
%! r = scene_of(0.4 * ones(8, 8, 8, 'single'));
%! r.FactorEmission = 2;
%! for style = {'AverageIntensity', 'MinimumIntensityProjection', 'MaximumIntensityProjection'}
%!   r.RenderingStyle = style{1};
%!   [img, alpha] = r.render();
%!   hit = alpha > 0;
%!   assert(any(hit(:)));
%!   red = img(:, :, 1);
%!   assert(double(red(hit)), 0.8 * ones(nnz(hit), 1), 1e-6);
%! end

%!test  % attenuation 0 is the MIP
%! d = rand(10, 10, 10, 'single');
%! r = scene_of(d);
%! r.RenderingStyle = 'MaximumIntensityProjection';
%! mip = r.render();
%! r.RenderingStyle = 'AttenuatedMaximumIntensityProjection';
%! r.Attenuation = 0;
%! assert(r.render(), mip, 1e-6);
%! r.Attenuation = 5;
%! attenuated = r.render();
%! assert(all(attenuated(:) <= mip(:) + 1e-6));
%! assert(any(attenuated(:) < mip(:) - 1e-3));

%!test  % isosurface of a ball: hit inside the silhouette (flat colour IsosurfaceValue * Color)
%! n = 24;
%! [x, y, z] = ndgrid(((1:n) - 0.5) / n * 2 - 1);
%! d = single(0.6 - sqrt(x.^2 + y.^2 + z.^2));
%! r = scene_of(d);
%! r.ImageResolution = [41 41];
%! r.RenderingStyle = 'Isosurface';
%! r.IsosurfaceValue = 0.1;
%! [img, alpha] = r.render();
%! assert(alpha(21, 21), single(1));
%! assert(alpha(1, 1), single(0));
%! assert(double(img(21, 21, 2)), 0.1, 1e-6);
%! % the silhouette's radius 0.5 world units seen from distance 6 with focal length 3
%! u = ((1:41) - 0.5) / 41 * 2 - 1;
%! [U, V] = meshgrid(u);
%! dist = 6 * sqrt(U.^2 + V.^2) ./ sqrt(U.^2 + V.^2 + 9);
%! assert(all(alpha(dist < 0.5 - 0.02) == 1));
%! assert(all(alpha(dist > 0.5 + 0.02) == 0));

%!test  % defaults
%! r = VolumeRender();
%! assert(r.RenderingStyle, 'VolumeRendering');
%! assert(r.IsosurfaceValue, 0.5);
%! assert(r.Attenuation, 1);

%!error <RenderingStyle must be one of> r = VolumeRender(); r.RenderingStyle = 'MIP';
%!error <RenderingStyle must be one of> r = VolumeRender(); r.RenderingStyle = 3;
%!error <Attenuation must be> r = VolumeRender(); r.Attenuation = -1;
%!error <IsosurfaceValue must be a finite real scalar> r = VolumeRender(); r.IsosurfaceValue = NaN;
