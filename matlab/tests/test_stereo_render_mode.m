% Tests of StereoRenderMode: members compare with == and ~=, work in switch and as defaults.

%!test
%! a = StereoRenderMode.RedCyan;
%! b = StereoRenderMode.LeftRightHorizontal;
%! assert(a == StereoRenderMode.RedCyan);
%! assert(~(a == b));
%! assert(a ~= b);
%! assert(char(a), 'RedCyan');
%! assert(char(b), 'LeftRightHorizontal');
%! assert(isa(a, 'StereoRenderMode'));

%!test
%! m = StereoRenderMode.LeftRightHorizontal;
%! switch m
%!   case StereoRenderMode.RedCyan
%!     got = 1;
%!   case StereoRenderMode.LeftRightHorizontal
%!     got = 2;
%!   otherwise
%!     got = 0;
%! end
%! assert(got, 2);

%!test  % the renderer's default, and setting it by member or by name
%! r = VolumeRender();
%! assert(r.StereoOutput == StereoRenderMode.RedCyan);
%! r.StereoOutput = StereoRenderMode.LeftRightHorizontal;
%! assert(r.StereoOutput == StereoRenderMode.LeftRightHorizontal);
%! r.StereoOutput = 'RedCyan';
%! assert(r.StereoOutput == StereoRenderMode.RedCyan);

%!error StereoRenderMode('RedCyan')
%!error id=volren:invalidArgument r = VolumeRender(); r.StereoOutput = 'blue';
%!error id=volren:invalidArgument r = VolumeRender(); r.StereoOutput = 3;
