% Version bookkeeping: unchanged volumes are not re-uploaded between render() calls, and a
% change of Data -- v.Data(mask) = x or r.VolumeEmission.Data(k) = x -- causes exactly one.
% memInfo's volumeUpdates counts volumes rendered at a new (Id, Version) -- what a GPU backend
% uploads -- on every backend; borrows + marks counts the views of MATLAB data the MEX made or
% marked changed. With a CUDA device (Backend 'auto') the device's own uploadCount is checked
% as well.

%!function [r, v] = scene()
%!  [i, j, k] = ndgrid(linspace(-1, 1, 12), linspace(-1, 1, 10), linspace(-1, 1, 8));
%!  v = Volume(single(exp(-2 * (i.^2 + j.^2 + k.^2))));
%!  r = VolumeRender();                   % auto: the GPU when there is one
%!  r.VolumeEmission = v;
%!  r.VolumeAbsorption = v;
%!  r.VolumeIllumination = Volume(HenyeyGreenstein(8));
%!  r.LightSources = LightSource([1, 2, -3], [1, 1, 1]);
%!  r.ImageResolution = [12, 10];
%!endfunction

%!function c = counts(r)
%!  s = r.memInfo();
%!  st = volren_mex('state');
%!  c = struct('updates', s.volumeUpdates, 'uploads', s.uploadCount, 'borrows', st.borrows, ...
%!             'marks', st.marks, 'gpu', strcmp(s.backend, 'cuda'));
%!endfunction

%!function check_delta(before, after, n)
%!  assert(after.updates - before.updates, n);
%!  assert((after.borrows + after.marks) - (before.borrows + before.marks), n);
%!  if after.gpu
%!    assert(after.uploads - before.uploads, n);
%!  end
%!endfunction

%!test  % first render: E = A is one volume; then unchanged re-renders upload nothing
%! [r, v] = scene();
%! c0 = counts(r);
%! r.render();
%! c1 = counts(r);
%! assert(c1.updates - c0.updates, 3);   % E = A, the reflection constant, the table
%! r.render();
%! r.rotate(0, 30, 0);                    % a new camera is not a new volume
%! r.FactorEmission = 2;
%! r.render();
%! check_delta(c1, counts(r), 0);

%!test  % v.Data(mask) = x: exactly one re-upload
%! [r, v] = scene();
%! r.render();
%! c1 = counts(r);
%! mask = v.Data > 0.5;
%! v.Data(mask) = 0.25;
%! r.render();
%! check_delta(c1, counts(r), 1);
%! r.render();
%! check_delta(c1, counts(r), 1);

%!test  % r.VolumeEmission.Data(k) = x: exactly one re-upload, and the image changes
%! [r, v] = scene();
%! a = r.render();
%! c1 = counts(r);
%! r.VolumeEmission.Data(5, 5, 4) = 2;
%! assert(v.Data(5, 5, 4), single(2));       % the same handle
%! b = r.render();
%! check_delta(c1, counts(r), 1);
%! assert(max(abs(a(:) - b(:))) > 0);

%!test  % a new version in the same memory keeps the view (marked changed): one re-upload
%! [r, v] = scene();
%! r.render();
%! c1 = counts(r);
%! d = v.Data;
%! v.Data = single(0);                    % d is now the only reference: changed in place
%! d(5, 5, 4) = 3;
%! v.Data = d;
%! img = r.render();
%! c2 = counts(r);
%! check_delta(c1, c2, 1);
%! % the image is the one of the new data (a fresh renderer, fresh volume, agrees)
%! fresh = VolumeRender('Backend', r.memInfo().backend);
%! w = Volume(d);
%! fresh.VolumeEmission = w; fresh.VolumeAbsorption = w; fresh.ImageResolution = [12 10];
%! fresh.VolumeIllumination = r.VolumeIllumination; fresh.LightSources = r.LightSources;
%! assert(img, fresh.render());

%!test  % several changes between two renders are still one re-upload
%! [r, v] = scene();
%! r.render();
%! c1 = counts(r);
%! v.Data(1) = 1;
%! v.Data(2) = 1;
%! v.Data = v.Data * 0.5;
%! r.render();
%! check_delta(c1, counts(r), 1);

%!test  % separate E and A: changing A re-uploads A only
%! [r, v] = scene();
%! a = Volume(v.Data * 0.5);
%! r.VolumeAbsorption = a;
%! r.render();
%! c1 = counts(r);
%! a.Data(3) = 0;
%! r.render();
%! check_delta(c1, counts(r), 1);

%!test  % a new table or a new gradient set counts like any volume
%! [r, v] = scene();
%! r.render();
%! c1 = counts(r);
%! r.VolumeIllumination = Volume(HenyeyGreenstein(8, 0.5));
%! r.render();
%! check_delta(c1, counts(r), 1);
%! [gx, gy, gz] = v.grad();
%! r.VolumeGradientX = gx; r.VolumeGradientY = gy; r.VolumeGradientZ = gz;
%! c2 = counts(r);
%! r.render();
%! check_delta(c2, counts(r), 3);
%! r.render();
%! check_delta(c2, counts(r), 3);

%!test  % a volume used by two renderers is one view of the data
%! [r, v] = scene();
%! r2 = VolumeRender();
%! r2.VolumeEmission = v; r2.VolumeAbsorption = v; r2.ImageResolution = [6 5];
%! r2.VolumeIllumination = r.VolumeIllumination; r2.LightSources = r.LightSources;
%! r.render();
%! st1 = volren_mex('state');
%! r2.render();
%! st2 = volren_mex('state');
%! assert(st2.borrows - st1.borrows, 1);   % only r2's own reflection constant
%! assert(r2.memInfo().volumeUpdates, 3);

%!test  % volumes are passed without copies: volren owns no bytes of a 4 MB volume
%! v = Volume(rand(100, 100, 100, 'single'));
%! r = VolumeRender('Backend', 'cpu');
%! r.VolumeEmission = v; r.VolumeAbsorption = v; r.ImageResolution = [8 8];
%! warning('off', 'volren:noReflectedLight', 'local');
%! before = volren_mex('state');
%! r.render();
%! after = volren_mex('state');
%! assert(after.hostBytesInUse - before.hostBytesInUse < 1e6);

%!test  % Volume's destructor drops the MEX's view of its data
%! before = volren_mex('state');
%! [r, v] = scene();
%! r.render();
%! during = volren_mex('state');
%! assert(during.cachedVolumes - before.cachedVolumes, 3);
%! clear r v
%! after = volren_mex('state');
%! assert(after.cachedVolumes, before.cachedVolumes);
