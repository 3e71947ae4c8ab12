function [status, out] = run_fresh_octave(folder, code, env)
    % run_fresh_octave  Run CODE in a new Octave process started in FOLDER, as a user would.
    %
    %   [status, out] = run_fresh_octave(folder, code, env) starts octave-cli with no
    %   startup files (--norc) in FOLDER, so that nothing is on its path but Octave's
    %   own, and runs CODE (a script's text, written to a file of its own elsewhere).
    %   ENV is a cell array of 'NAME=value' (set for the process) and '-NAME'
    %   (removed from its environment). Returns the exit status (0: CODE ran without
    %   an error) and the output, stdout and stderr together.
    if nargin < 3
        env = {};
    end
    octave = fullfile(OCTAVE_HOME(), 'bin', 'octave-cli');
    script = fullfile(volren_test_dir(), 'session.m');
    fid = fopen(script, 'w');
    fwrite(fid, code);
    fclose(fid);
    assignments = '';
    for k = 1:numel(env)
        if env{k}(1) == '-'
            assignments = [assignments, ' -u ', env{k}(2:end)]; %#ok<AGROW>
        else
            assignments = [assignments, ' "', env{k}, '"']; %#ok<AGROW>
        end
    end
    cmd = sprintf('cd "%s" && env%s "%s" -H --no-gui --norc --eval "source(''%s'')" 2>&1', ...
                  folder, assignments, octave, script);
    [status, out] = system(cmd);
end
