% Tests of VolumeRender's transfer functions (docs/transfer.md): Colormap, Alphamap and
% DataLimits, checked against renders whose answer follows from the rule without the renderer
% (the grey map is the plain image, a single-hue map is one channel of it, an all-zero alphamap
% absorbs nothing), and the errors for bad values.

%!function r = ramp_scene()
%!  % A smooth ramp along x with a bump, emission = absorption, on the CPU backend.
%!  [x, y, z] = ndgrid(linspace(0, 1, 20), linspace(0, 1, 16), linspace(0, 1, 12));
%!  data = single(x .* (0.5 + 0.5 * exp(-((y - 0.5).^2 + (z - 0.5).^2) / 0.05)));
%!  v = Volume(data);
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.FactorAbsorption = 3;
%!  r.ImageResolution = [24, 20];
%!  r.rotate(10, 20, 0);
%!endfunction

%!test  % defaults
%! r = VolumeRender();
%! assert(isempty(r.Colormap));
%! assert(isempty(r.Alphamap));
%! assert(isempty(r.DataLimits));

%!test  % the grey map on a windowed volume is the plain image; C still multiplies
%! r = ramp_scene();
%! r.DataLimits = [0 0.8];
%! r.Color = [1 0.5 0.25];
%! plain = r.render();
%! r.Colormap = 'grey';
%! grey = r.render();
%! assert(max(plain(:)) > 0);
%! assert(grey, plain, 1e-6 * max(plain(:)));
%! r.Colormap = [0 0 0; 1 1 1];   % the same map as N x 3 rows
%! assert(r.render(), plain, 1e-6 * max(plain(:)));

%!test  % a single-hue map colours one channel: green = the grey image's green channel
%! r = ramp_scene();
%! r.DataLimits = [0 1];
%! r.Colormap = 'gray';
%! grey = r.render();
%! r.Colormap = 'green';
%! green = r.render();
%! assert(all(all(all(green(:, :, [1 3]) == 0))));
%! assert(green(:, :, 2), grey(:, :, 2), 1e-6 * max(grey(:)));
%! r.Colormap = [0 0 0; 0 1 0];
%! assert(r.render(), green, 1e-6 * max(grey(:)));

%!test  % Alphamap replaces the absorption volume: all zero absorbs (and so shows) nothing
%! r = ramp_scene();
%! r.Colormap = 'viridis';
%! assert(max(max(max(r.render()))) > 0);
%! r.Alphamap = zeros(1, 8);
%! assert(max(max(max(r.render()))), single(0));
%! r.Alphamap = [0 0; 1 0];
%! assert(max(max(max(r.render()))), single(0));

%!test  % a vector alphamap is the same as its [t absorption] rows spread over [0, 1]
%! r = ramp_scene();
%! r.Colormap = 'magma';
%! r.Alphamap = [0 2 8];
%! a = r.render();
%! r.Alphamap = [0 0; 0.5 2; 1 8];
%! b = r.render();
%! assert(max(a(:)) > 0);
%! assert(a, b, 1e-6 * max(a(:)));

%!error id=volren:invalidArgument r = VolumeRender(); r.Colormap = [1 2];
%!error id=volren:invalidArgument r = VolumeRender(); r.Colormap = [0 0 0; -1 0 0];
%!error id=volren:invalidArgument r = VolumeRender(); r.Alphamap = -1;
%!error id=volren:invalidArgument r = VolumeRender(); r.Alphamap = [0 1; 2 1];
%!error id=volren:invalidArgument r = VolumeRender(); r.DataLimits = [2 1];
%!error <Colormap.*unknown colormap> r = ramp_scene(); r.Colormap = 'jet'; r.render();

%!test  % the MATLAB example of docs/transfer.md runs as written
%! root = fileparts(fileparts(which('volren_setup')));
%! text = fileread(fullfile(root, 'docs', 'transfer.md'));
%! blocks = regexp(text, '```matlab\n(.*?)```', 'tokens');
%! assert(numel(blocks), 1);
%! eval(blocks{1}{1});
%! assert(size(img), [128 128 3]);
%! assert(max(img(:)) > 0);
