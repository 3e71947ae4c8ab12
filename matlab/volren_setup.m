function added = volren_setup()
    % volren_setup  Put the toolbox's replacements on the path where a function is missing.
    %
    %   volren_setup() adds matlab/compat/<name> for each of h5read, h5readatt,
    %   VideoWriter, immovie and implay that is not already a function on the
    %   path. GNU Octave runs it by itself when the toolbox folder is added with
    %   addpath (through the folder's PKG_ADD file); in MATLAB, which has all of
    %   them, it adds nothing. added = volren_setup() returns the names added.
    %
    %   The replacements read HDF5 through libhdf5 and write movies through the
    %   project's movie writer (MP4/H.264 or numbered PNGs), both in volren_mex.
    %
    %   See also volren_build, h5read, VideoWriter.
    here = fileparts(mfilename('fullpath'));
    names = {'h5read', 'h5readatt', 'VideoWriter', 'immovie', 'implay'};
    added = {};
    for k = 1:numel(names)
        if exist(names{k}) == 0 %#ok<EXIST> -- any kind of definition counts
            addpath(fullfile(here, 'compat', names{k}));
            added{end + 1} = names{k}; %#ok<AGROW>
        end
    end
end
