% ClipPlanes, ClipBoxes and ClipUnits (docs/clipping.md): closed forms of a uniform cube seen
% along z (the opacity of a kept chord L is 1 - exp(-a*L), up to one step of the sample grid),
% nothing changes where a clip object holds the whole volume, and bad values fail at once
% naming the property.

%!function r = cube(a)
%!  v = Volume(single(a * ones(8, 8, 8)));
%!  r = VolumeRender('Backend', 'cpu');
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.ImageResolution = [5, 5];
%!  r.FocalLength = 30;       % rays almost along +z: through the z faces of the box [-1, 1]^3
%!  r.DistanceToObject = 40;
%!  r.OpacityThreshold = 1;
%!endfunction

%!test  % a plane through the middle halves the optical depth
%! a = 0.5;
%! step = 1 / (2.2 * sqrt(8^2 + 8^2));   % SPEC §4 default for 8 x 8 x 8
%! r = cube(a);
%! [~, full] = r.render();
%! r.ClipPlanes = [0, 0, 1, 0];          % keeps z >= 0
%! [~, half] = r.render();
%! L = 2;                               % the centre pixel's ray (u = v = 0) runs along z
%! assert(abs(full(3, 3) - (1 - exp(-a * L))) <= 1.5 * a * step);
%! assert(abs(half(3, 3) - (1 - exp(-a * L / 2))) <= 1.5 * a * step);

%!test  % a box keeps its chord; physical units are ElementSizeUm units from the centre
%! a = 1;
%! step = 1 / (2.2 * sqrt(8^2 + 8^2));
%! r = cube(a);
%! r.ClipBoxes = [0, 0, 0.25, 1, 1, 0.5];   % z in [0, 0.5]
%! [~, box] = r.render();
%! assert(abs(box(3, 3) - (1 - exp(-a * 0.5))) <= 1.5 * a * step);
%! r.ClipBoxes = [];
%! r.ElementSizeUm = [2, 2, 2];              % the x extent 2 (world) is 16 physical units
%! r.ClipUnits = 'physical';
%! r.ClipPlanes = [0, 0, -1, -4];            % z <= 4 physical = 0.5 world: three quarters
%! [~, plane] = r.render();
%! assert(abs(plane(3, 3) - (1 - exp(-a * 1.5))) <= 1.5 * a * step);

%!test  % clip objects that hold the whole volume change nothing, bit for bit
%! [i, j, k] = ndgrid(linspace(-1, 1, 12), linspace(-1, 1, 10), linspace(-1, 1, 8));
%! v = Volume(single(exp(-3 * (i.^2 + j.^2 + k.^2))));
%! r = VolumeRender('Backend', 'cpu');
%! r.VolumeEmission = v;
%! r.VolumeAbsorption = v;
%! r.FactorAbsorption = 5;
%! r.ImageResolution = [16, 12];
%! r.rotate(20, 30, 0);
%! plain = r.render();
%! r.ClipPlanes = [1, 0, 0, -2; 0, 1, 1, -5];
%! r.ClipBoxes = [0, 0, 0, 4, 4, 4];
%! assert(isequal(r.render(), plain));
%! r.ClipPlanes = [1, 0, 0, 0];
%! cut = r.render();
%! assert(max(abs(cut(:) - plain(:))) > 1e-3);

%!error <ClipPlanes\(2, 1:3\)> r = VolumeRender(); r.ClipPlanes = [1, 0, 0, 0; 0, 0, 0, 1];
%!error <ClipBoxes\(1, 4:6\)> r = VolumeRender(); r.ClipBoxes = [0, 0, 0, 1, 0, 1];
%!error <ClipPlanes must be a finite real N x 4> r = VolumeRender(); r.ClipPlanes = [1, 0, 0];
%!error <ClipBoxes must be a finite real N x 6> r = VolumeRender(); r.ClipBoxes = [0, 0, 0, 1, NaN, 1];
%!error <ClipUnits must be 'box' or 'physical'> r = VolumeRender(); r.ClipUnits = 'mm';

%!test  % a refused assignment keeps the value
%! r = VolumeRender();
%! r.ClipPlanes = [0, 1, 0, 0.25];
%! try
%!   r.ClipPlanes = [0, 0, 0, 0];
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%! end
%! assert(isequal(r.ClipPlanes, [0, 1, 0, 0.25]));
