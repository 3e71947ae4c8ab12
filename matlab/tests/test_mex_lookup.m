% The toolbox finds its MEX file by itself once its folder is on the path (volren_setup, run by
% PKG_ADD): in $VOLREN_BUILD_DIR/matlab, beside the .m files, or in the repository's
% build/matlab, in that order; without one, the first call raises volren:noMex with the build
% instructions. Each case is a fresh Octave on a copy of the toolbox's .m files in a folder of
% its own, given only addpath.

%!function toolbox = copy_toolbox(root)
%!  % The toolbox's .m files, PKG_ADD, PKG_DEL and compat/ copied to ROOT/matlab, no MEX file.
%!  source = fileparts(which('volren_setup'));
%!  toolbox = fullfile(root, 'matlab');
%!  mkdir(toolbox);
%!  files = dir(fullfile(source, '*.m'));
%!  for f = [{'PKG_ADD', 'PKG_DEL'}, {files.name}]
%!    copyfile(fullfile(source, f{1}), toolbox);
%!  end
%!  copyfile(fullfile(source, 'compat'), fullfile(toolbox, 'compat'));
%!  assert(isempty(dir(fullfile(toolbox, 'volren_mex.*'))));
%!endfunction

%!function put_mex(folder)
%!  % A copy of the MEX file of this build in FOLDER.
%!  if ~exist(folder, 'dir')
%!    mkdir(folder);
%!  end
%!  copyfile(fullfile(getenv('VOLREN_TEST_BINARY_DIR'), ['volren_mex.', mexext()]), folder);
%!endfunction

%!function out = run_ok(code, env)
%!  [status, out] = run_fresh_octave(volren_test_dir(), code, env);
%!  if status ~= 0
%!    error('test:session', 'the session failed (%d):\n%s', status, out);
%!  end
%!endfunction

%!test  % no MEX file anywhere: volren:noMex naming the folders and the build; then built, found
%! root = volren_test_dir();
%! toolbox = copy_toolbox(root);
%! empty = volren_test_dir();
%! build = fullfile(root, 'build', 'matlab');
%! mex = fullfile(getenv('VOLREN_TEST_BINARY_DIR'), ['volren_mex.', mexext()]);
%! code = sprintf(['addpath(''%s'');\n', ...
%!                 'try, Volume(1); catch e, printf(''[%%s] %%s\\n'', e.identifier, e.message); end\n', ...
%!                 'try, h5read(''x.h5'', ''/a''); catch e, printf(''[%%s]\\n'', e.identifier); end\n', ...
%!                 'mkdir(''%s''); copyfile(''%s'', ''%s'');\n', ...
%!                 'v = Volume(ones(2, 2, 2)); printf(''size=%%s\\n'', mat2str(v.size()));\n', ...
%!                 'printf(''mex=%%s\\n'', which(''volren_mex''));\n'], ...
%!                toolbox, build, mex, build);
%! out = run_ok(code, {['VOLREN_BUILD_DIR=', empty]});
%! assert(numel(strfind(out, '[volren:noMex]')) == 2, '%s', out);
%! assert(~isempty(strfind(out, 'is not built')), '%s', out);
%! assert(~isempty(strfind(out, 'cmake -S . -B build && cmake --build build -j2')), '%s', out);
%! assert(~isempty(strfind(out, 'volren_build')), '%s', out);
%! assert(~isempty(strfind(out, [empty, '/matlab, ', toolbox, ', ', build])), '%s', out);
%! assert(isempty(strfind(out, 'undefined')), '%s', out);
%! % built after addpath: the next call finds it, without a restart
%! assert(~isempty(strfind(out, 'size=[2 2 2]')), '%s', out);
%! assert(~isempty(strfind(out, ['mex=', build, '/volren_mex.', mexext()])), '%s', out);

%!test  % the README build's <repository>/build/matlab; the toolbox's folders go with rmpath
%! root = volren_test_dir();
%! toolbox = copy_toolbox(root);
%! put_mex(fullfile(root, 'build', 'matlab'));
%! code = sprintf(['addpath(''%s'');\n', ...
%!                 'printf(''mex=%%s\\n'', which(''volren_mex''));\n', ...
%!                 'v = Volume(ones(2, 2, 2)); printf(''size=%%s\\n'', mat2str(v.size()));\n', ...
%!                 'rmpath(''%s'');\n', ...
%!                 'printf(''after=%%d %%d\\n'', exist(''volren_mex''), exist(''imcomplement''));\n'], ...
%!                toolbox, toolbox);
%! out = run_ok(code, {'-VOLREN_BUILD_DIR'});
%! assert(~isempty(strfind(out, ['mex=', root, '/build/matlab/volren_mex.', mexext()])), '%s', out);
%! assert(~isempty(strfind(out, 'size=[2 2 2]')), '%s', out);
%! assert(~isempty(strfind(out, 'after=0 0')), '%s', out);

%!test  % VOLREN_BUILD_DIR comes first; without it, the MEX file beside the .m files (where
%!      % volren_build writes it, and an installed share/volren/matlab keeps it)
%! root = volren_test_dir();
%! toolbox = copy_toolbox(root);
%! put_mex(toolbox);
%! other = volren_test_dir();
%! put_mex(fullfile(other, 'matlab'));
%! code = sprintf(['addpath(''%s''); printf(''first=%%s\\n'', which(''volren_mex''));\n', ...
%!                 'rmpath(''%s''); setenv(''VOLREN_BUILD_DIR'', '''');\n', ...
%!                 'addpath(''%s''); printf(''then=%%s\\n'', which(''volren_mex'')); Volume(1);\n'], ...
%!                toolbox, toolbox, toolbox);
%! out = run_ok(code, {['VOLREN_BUILD_DIR=', other]});
%! assert(~isempty(strfind(out, ['first=', other, '/matlab/volren_mex.', mexext()])), '%s', out);
%! assert(~isempty(strfind(out, ['then=', toolbox, '/volren_mex.', mexext()])), '%s', out);
