% The "Use" example of docs/matlab.md, read from the file itself so that the docs and this test
% cannot drift apart, runs as written in a fresh Octave started in a folder outside the
% repository, with nothing on the path but the documented addpath: the toolbox finds the MEX
% file of the CMake build by itself (volren_setup through PKG_ADD). The one change is the
% placeholder /path/to/volren, replaced by this repository; the data is the phantom at 80x50x50
% instead of the comment's 800x500x500.

%!test
%! toolbox = fileparts(which('volren_setup'));
%! root = fileparts(toolbox);
%! text = fileread(fullfile(root, 'docs', 'matlab.md'));
%! blocks = regexp(text, '```matlab\n(.*?)```', 'tokens');
%! first = 'addpath(''/path/to/volren/matlab'');';
%! found = blocks(cellfun(@(b) strncmp(b{1}, first, numel(first)), blocks));
%! assert(numel(found) == 1, 'docs/matlab.md: expected one matlab block starting %s', first);
%! snippet = strrep(found{1}{1}, '/path/to/volren', root);
%! assert(~isempty(strfind(snippet, 'imwrite(')));    % it writes brain.png
%! folder = volren_test_dir();
%! write_phantom_h5(fullfile(folder, 'phantom.h5'), [80 50 50]);
%! build = fileparts(getenv('VOLREN_TEST_BINARY_DIR'));   % <build>/matlab -> <build>
%! [status, out] = run_fresh_octave(folder, snippet, {['VOLREN_BUILD_DIR=', build]});
%! if status ~= 0
%!   error('test:docs', 'the docs example failed (%d):\n%s', status, out);
%! end
%! img = imread(fullfile(folder, 'brain.png'));
%! assert(size(img), [50 80 3]);                      % ImageResolution = size(v.Data, [1 2])
%! assert(max(img(:)) > min(img(:)));
%! assert(max(img(:)), intmax(class(img)));          % normalizeImage: the brightest is white
