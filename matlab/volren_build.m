function volren_build(buildDir)
    % volren_build  Build the toolbox's MEX file volren_mex in this folder.
    %
    %   volren_build() builds the volren C++ library with CMake (in <repo>/build,
    %   or in the folder named by the environment variable VOLREN_BUILD_DIR),
    %   then compiles the MEX sources (matlab/src/mex_*.cpp, listed in the flags
    %   file below) against it into matlab/volren_mex (.mex in GNU Octave through
    %   mkoctfile --mex, .mexa64 in MATLAB through mex).
    %   volren_build(buildDir) uses that CMake build folder.
    %
    %   The libraries to link are read from <buildDir>/matlab/volren_mex_flags.txt,
    %   which CMake writes when it links its helper target volren_mex_linkinfo,
    %   so this build links exactly what CMake links. The CUDA
    %   backend is included when the CMake build has it (VOLREN_CUDA=ON); the MEX
    %   sources have no CUDA code, so plain mex suffices in MATLAB.
    %
    %   Needs cmake and a C++20 compiler on the PATH. From a shell, the same is
    %   cmake --build <buildDir> --target volren_octave.
    %
    %   See also volren_setup.
    here = fileparts(mfilename('fullpath'));
    root = fileparts(here);
    if nargin < 1 || isempty(buildDir)
        buildDir = getenv('VOLREN_BUILD_DIR');
        if isempty(buildDir)
            buildDir = fullfile(root, 'build');
        end
    end
    isOctave = exist('OCTAVE_VERSION', 'builtin') ~= 0;

    % Configure when needed, then build the library and its recorded MEX link.
    if ~exist(fullfile(buildDir, 'CMakeCache.txt'), 'file')
        run_command(sprintf('cmake -S "%s" -B "%s"', root, buildDir));
    end
    run_command(sprintf('cmake --build "%s" --target volren_mex_linkinfo -j2', buildDir));
    flagsFile = fullfile(buildDir, 'matlab', 'volren_mex_flags.txt');
    if ~exist(flagsFile, 'file')
        error('volren:io', ...
              'volren_build: %s is missing; configure with -DVOLREN_BUILD_OCTAVE=ON', ...
              flagsFile);
    end
    [cxxflags, include, sources, links] = read_flags(flagsFile);

    output = fullfile(here, 'volren_mex');
    if isOctave
        old = getenv('CXXFLAGS');
        setenv('CXXFLAGS', cxxflags);
        cleanup = onCleanup(@() setenv('CXXFLAGS', old));
        olddir = cd(here);
        back = onCleanup(@() cd(olddir));
        [out, status] = mkoctfile('--mex', '-o', [output, '.mex'], ['-I', include], ...
                                  sources{:}, links{:});
        % mkoctfile leaves one object per source here.
        for k = 1:numel(sources)
            [~, name] = fileparts(sources{k});
            if exist(fullfile(here, [name, '.o']), 'file')
                delete(fullfile(here, [name, '.o']));
            end
        end
        if status ~= 0
            error('volren:internal', 'volren_build: mkoctfile failed:\n%s', out);
        end
        fprintf('volren_build: wrote %s.mex\n', output);
    else
        % MATLAB: mex takes -L/-l and archives the same way.
        mex(['CXXFLAGS=$CXXFLAGS ', cxxflags], '-output', output, ['-I', include], ...
            sources{:}, links{:});
        fprintf('volren_build: wrote %s.%s\n', output, mexext());
    end
end

function run_command(cmd)
    fprintf('volren_build: %s\n', cmd);
    status = system(cmd);
    if status ~= 0
        error('volren:internal', 'volren_build: command failed (%d): %s', status, cmd);
    end
end

function [cxxflags, include, sources, links] = read_flags(file)
    text = fileread(file);
    lines = regexp(text, '\r?\n', 'split');
    cxxflags = '';
    include = '';
    sources = {};
    links = {};
    for k = 1:numel(lines)
        line = lines{k};
        eq = find(line == '=', 1);
        if isempty(eq)
            continue;
        end
        key = line(1:eq - 1);
        value = line(eq + 1:end);
        switch key
            case 'cxxflags'
                cxxflags = value;
            case 'include'
                include = value;
            case 'source'
                sources{end + 1} = value; %#ok<AGROW>
            case 'link'
                links{end + 1} = value; %#ok<AGROW>
        end
    end
end
