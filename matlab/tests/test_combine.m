% Tests of VolumeRender.PassCombine and VolumeRender.Channels (docs/combine.md): two constant
% slabs filling the unit cube, whose centre pixel is known in closed form, rendered summed and
% composited; one pass composited equals the plain render; bad values name the property.

%!function r = slab(e, a, color)
%!  % A constant slab: emission e, absorption a, colour COLOR, no early termination.
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = Volume(single(e));
%!  r.VolumeAbsorption = Volume(single(a));
%!  r.Color = color;
%!  r.OpacityThreshold = 1;
%!  r.ImageResolution = [5 5];
%!endfunction

%!function s = red_alone_plus(red, green)
%!  % RED rendered without its channels, plus GREEN rendered alone.
%!  channels = red.Channels;
%!  red.Channels = [];
%!  s = red.render() + green.render();
%!  red.Channels = channels;
%!endfunction

%!test  % defaults
%! r = VolumeRender();
%! assert(r.PassCombine, 'sum');
%! assert(isempty(r.Channels));

%!test  % summed and composited slabs: the centre ray crosses the cube in 7 samples (SPEC §4)
%! warning('off', 'volren:noReflectedLight', 'local');
%! red = slab(2, 1, [1 0 0]);
%! green = slab(1, 3, [0 1 0]);
%! red.Channels = green;
%! step = 1 / (2.2 * sqrt(2));
%! [img, alpha] = red.render();
%! assert(double(img(3, 3, 1)), 2 * step * (1 - exp(-7 * step)), 1e-6);
%! assert(double(img(3, 3, 2)), 1 * step * (1 - exp(-21 * step)), 1e-6);
%! % the sum is the two renders added
%! assert(img, red_alone_plus(red, green), 1e-6);
%! red.PassCombine = 'composite';
%! [img, alpha] = red.render();
%! opacity = 1 - exp(-7 * 4 * step);
%! assert(double(alpha(3, 3)), opacity, 1e-6);
%! assert(double(img(3, 3, 1)), (1 * 2 * step / 4) * opacity, 1e-6);
%! assert(double(img(3, 3, 2)), (3 * 1 * step / 4) * opacity, 1e-6);
%! % a cell of channels is the same
%! red.Channels = {green};
%! assert(red.render(), img, 0);

%!test  % one pass composited is the plain render
%! warning('off', 'volren:noReflectedLight', 'local');
%! r = VolumeRender('Backend', 'cpu');
%! [x, y, z] = ndgrid(linspace(-1, 1, 12), linspace(-1, 1, 10), linspace(-1, 1, 8));
%! v = Volume(single(max(0, 1 - x.^2 - y.^2 - z.^2)));
%! r.VolumeEmission = v;
%! r.VolumeAbsorption = v;
%! r.ImageResolution = [16 12];
%! r.rotate(20, 30, 0);
%! plain = r.render();
%! r.PassCombine = 'composite';
%! assert(r.render(), plain, 1e-5 * max(plain(:)));

%!test  % a channel's bad property names the channel
%! warning('off', 'volren:noReflectedLight', 'local');
%! red = slab(2, 1, [1 0 0]);
%! green = slab(1, 3, [0 1 0]);
%! green.VolumeAbsorption = false;
%! red.Channels = green;
%! try
%!   red.render();
%!   error('test:noError', 'expected an error');
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%!   assert(~isempty(strfind(err.message, 'Channels(1)')), err.message);
%! end

%!error id=volren:invalidArgument r = VolumeRender(); r.PassCombine = 'mix';
%!error id=volren:invalidArgument r = VolumeRender(); r.PassCombine = 1;
%!error id=volren:invalidArgument r = VolumeRender(); r.Channels = 3;
%!error id=volren:invalidArgument r = VolumeRender(); r.Channels = {3};
