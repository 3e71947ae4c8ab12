function [added, mexFolder, searched] = volren_setup(action)
    % volren_setup  Find the toolbox's MEX file and add missing replacements to the path.
    %
    %   volren_setup() does two things:
    %   - It finds the MEX file volren_mex (volren_mex.mex in GNU Octave,
    %     volren_mex.mexa64 in MATLAB) and puts its folder on the path. It looks,
    %     in this order, in
    %       1. <VOLREN_BUILD_DIR>/matlab, when the environment variable
    %          VOLREN_BUILD_DIR names a CMake build folder;
    %       2. this folder, beside the .m files (where volren_build writes it,
    %          and where an installed toolbox, share/volren/matlab, keeps it);
    %       3. <repository>/build/matlab, where the README's CMake build
    %          (cmake -S . -B build && cmake --build build) writes it.
    %     When none has it, calling any toolbox function that needs it raises
    %     volren:noMex, whose message says how to build it.
    %   - It adds matlab/compat/<name> for each of h5read, h5readatt,
    %     VideoWriter, immovie, implay and imcomplement that is not already a
    %     function on the path.
    %
    %   GNU Octave runs it by itself when the toolbox folder is added with
    %   addpath (through the folder's PKG_ADD file). In MATLAB, which has the
    %   replacements' functions and does not read PKG_ADD, run it once after
    %   addpath unless the MEX file sits beside the .m files.
    %
    %   [added, mexFolder, searched] = volren_setup() returns the names of the
    %   replacements added, the folder of the MEX file found ('' for none) and
    %   the folders searched. volren_setup('remove') takes off the path what
    %   volren_setup() may have added (Octave's PKG_DEL runs it on rmpath).
    %
    %   See also volren_build, h5read, VideoWriter.
    here = fileparts(mfilename('fullpath'));
    names = {'h5read', 'h5readatt', 'VideoWriter', 'immovie', 'implay', 'imcomplement'};
    searched = mex_folders(here);
    fallback = fullfile(here, 'compat', 'nomex');
    if nargin > 0
        if ~ischar(action) || ~strcmp(action, 'remove')
            error('volren:invalidArgument', 'volren_setup: the only action is ''remove''');
        end
        dirs = [cellfun(@(n) fullfile(here, 'compat', n), names, 'UniformOutput', false), ...
                searched(~strcmp(searched, here)), {fallback}];
        onPath = strsplit(path(), pathsep());
        for k = 1:numel(dirs)
            if any(strcmp(dirs{k}, onPath))
                rmpath(dirs{k});
            end
        end
        added = {};
        mexFolder = '';
        return;
    end

    added = {};
    for k = 1:numel(names)
        if exist(names{k}) == 0 %#ok<EXIST> -- any kind of definition counts
            addpath(fullfile(here, 'compat', names{k}));
            added{end + 1} = names{k}; %#ok<AGROW>
        end
    end

    mexFolder = '';
    file = ['volren_mex.', mexext()];
    for k = 1:numel(searched)
        if exist(fullfile(searched{k}, file), 'file')
            mexFolder = searched{k};
            break;
        end
    end
    onPath = strsplit(path(), pathsep());
    if ~isempty(mexFolder)
        if any(strcmp(fallback, onPath))
            rmpath(fallback);
        end
        if ~strcmp(mexFolder, here)
            addpath(mexFolder);   % in front, so that it is the one called
        end
    elseif exist('volren_mex') ~= 3 && ~any(strcmp(fallback, onPath)) %#ok<EXIST>
        % No MEX file anywhere: a volren_mex.m at the end of the path raises volren:noMex
        % with the build instructions, and gives way to any MEX file put on the path later.
        addpath(fallback, '-end');
    end
end

function dirs = mex_folders(here)
    dirs = {};
    buildDir = getenv('VOLREN_BUILD_DIR');
    if ~isempty(buildDir)
        dirs{end + 1} = fullfile(buildDir, 'matlab');
    end
    dirs{end + 1} = here;
    dirs{end + 1} = fullfile(fileparts(here), 'build', 'matlab');
end
