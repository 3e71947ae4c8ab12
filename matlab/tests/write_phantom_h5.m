function write_phantom_h5(file, dims)
    % write_phantom_h5  Write the case-study phantom (SPEC §13) of size DIMS as an HDF5 file.
    %   Datasets /anatomy/average_brain and /expression/3A10 with the attribute
    %   element_size_um, as `volren phantom FILE.h5 --size ...` writes them. Uses the CLI
    %   when the environment names it (VOLREN_CLI), else the MEX file.
    folder = fileparts(file);
    if ~isempty(folder) && ~exist(folder, 'dir')
        mkdir(folder);
    end
    cli = getenv('VOLREN_CLI');
    if ~isempty(cli)
        cmd = sprintf('"%s" phantom "%s" --size %d %d %d', cli, file, dims);
        [status, out] = system(cmd);
        if status ~= 0
            error('volren:io', 'write_phantom_h5: %s failed:\n%s', cmd, out);
        end
        return;
    end
    [anatomy, expression, spacing] = volren_mex('phantom', dims, 1);
    if exist(file, 'file')
        delete(file);
    end
    volren_mex('h5write', file, '/anatomy/average_brain', anatomy, spacing);
    volren_mex('h5write', file, '/expression/3A10', expression, spacing);
end
