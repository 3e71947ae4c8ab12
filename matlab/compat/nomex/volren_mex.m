function varargout = volren_mex(varargin)
    % volren_mex  Stand-in for the toolbox's MEX file while it is not built: raises volren:noMex.
    %
    %   volren_setup puts this folder at the end of the path when it finds no MEX
    %   file volren_mex, so that the first toolbox call says how to build one
    %   instead of "'volren_mex' undefined". Any volren_mex MEX file on the path
    %   comes first. When one has been built since (a new build, or a folder given
    %   by VOLREN_BUILD_DIR), this looks again, and hands the call on to it.
    %
    %   See also volren_setup, volren_build.
    [~, found, searched] = volren_setup();
    self = [mfilename('fullpath'), '.m'];
    if ~isempty(found) && exist('volren_mex') == 3 && ~strcmp(which('volren_mex'), self) %#ok<EXIST>
        [varargout{1:nargout}] = volren_mex(varargin{:});
        return;
    end
    toolbox = fileparts(fileparts(fileparts(self)));
    root = fileparts(toolbox);
    where = 'the volren repository';
    if exist(fullfile(root, 'CMakeLists.txt'), 'file')
        where = sprintf('the volren repository (%s)', root);
    end
    error('volren:noMex', ...
          ['volren_mex.%s, the toolbox''s MEX file, is not built: it is not in %s.\n', ...
           'Build it from a shell in %s:\n', ...
           '  cmake -S . -B build && cmake --build build -j2\n', ...
           '(only the MEX file: cmake --build build --target volren_octave), or in Octave:\n', ...
           '  cd %s, volren_build\n', ...
           'For a build in another folder, set VOLREN_BUILD_DIR to it before addpath, ', ...
           'or addpath its matlab/ folder.'], ...
          mexext(), strjoin(searched, ', '), where, toolbox);
end
