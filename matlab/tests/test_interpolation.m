% Interpolation (docs/interpolation.md): each filter reproduces a uniform volume (closed form),
% the cubic filters reach the library (their image differs from the trilinear one), a channel
% keeps its own filter, and the argument errors.

%!function r = scene_of(data)
%!  v = Volume(data);
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.ImageResolution = [17 17];
%!endfunction

%!test  % the MIP of a uniform volume is its value with every filter
%! r = scene_of(0.4 * ones(8, 8, 8, 'single'));
%! r.RenderingStyle = 'MaximumIntensityProjection';
%! for name = {'trilinear', 'cubic_bspline', 'catmull_rom'}
%!   r.Interpolation = name{1};
%!   [img, alpha] = r.render();
%!   hit = alpha > 0;
%!   assert(any(hit(:)));
%!   red = img(:, :, 1);
%!   assert(double(red(hit)), 0.4 * ones(nnz(hit), 1), 1e-6);
%! end

%!test  % the cubic filters change the image of random data; a channel keeps its own filter
%! rand('seed', 3);
%! d = rand(9, 9, 9, 'single');
%! r = scene_of(d);
%! r.FactorAbsorption = 3;
%! tri = r.render();
%! r.Interpolation = 'cubic_bspline';
%! bsp = r.render();
%! r.Interpolation = 'catmull_rom';
%! cr = r.render();
%! assert(max(abs(double(bsp(:)) - double(tri(:)))) > 1e-3);
%! assert(max(abs(double(cr(:)) - double(bsp(:)))) > 1e-3);
%! base = scene_of(zeros(9, 9, 9, 'single'));
%! ch = scene_of(d);
%! ch.FactorAbsorption = 3;
%! ch.Interpolation = 'catmull_rom';
%! base.Channels = ch;
%! both = base.render();
%! assert(double(both(:)), double(cr(:)), 1e-5);

%!test  % default
%! r = VolumeRender();
%! assert(r.Interpolation, 'trilinear');

%!error <Interpolation must be one of> r = VolumeRender(); r.Interpolation = 'cubic';
%!error <Interpolation must be one of> r = VolumeRender(); r.Interpolation = 2;
