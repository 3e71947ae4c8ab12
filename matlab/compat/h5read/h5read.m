function data = h5read(filename, datasetname, start, count, stride)
    % h5read  Read an HDF5 dataset (the toolbox's replacement where h5read is missing).
    %
    %   data = h5read(filename, datasetname) reads the whole dataset. As in MATLAB,
    %   the dimensions come out reversed from the file's (C order) shape, so a
    %   dataset stored with shape (nz, ny, nx) gives an nx x ny x nz array -- the
    %   (x, y, z) indexing Volume expects. float32, uint8 and uint16 datasets keep
    %   their class (single, uint8, uint16); other numeric types are converted to
    %   single with a warning (volren:hdf5Conversion).
    %
    %   data = h5read(filename, datasetname, start, count [, stride]) reads a
    %   block: start is 1-based, count may be Inf (to the end), as in MATLAB.
    %
    %   Errors: volren:io (missing file or dataset), volren:unsupported (a type
    %   that cannot be read). Reads through libhdf5 in volren_mex.
    %
    %   See also h5readatt, Volume.
    if nargin < 2
        error('volren:invalidArgument', 'h5read: expected h5read(filename, datasetname)');
    end
    data = volren_mex('h5read', filename, datasetname);
    if nargin < 3
        return;
    end
    if nargin < 4
        error('volren:invalidArgument', 'h5read: start needs count');
    end
    n = ndims(data);
    sz = size(data);
    if nargin < 5
        stride = ones(1, n);
    end
    if numel(start) ~= n || numel(count) ~= n || numel(stride) ~= n
        error('volren:invalidArgument', 'h5read: start, count and stride need %d elements', n);
    end
    idx = cell(1, n);
    for d = 1:n
        if start(d) < 1 || start(d) > sz(d) || start(d) ~= round(start(d)) || stride(d) < 1
            error('volren:invalidArgument', 'h5read: start/stride out of range in dimension %d', d);
        end
        if isinf(count(d))
            last = sz(d);
        else
            last = start(d) + (count(d) - 1) * stride(d);
        end
        if last > sz(d)
            error('volren:invalidArgument', 'h5read: the block exceeds dimension %d', d);
        end
        idx{d} = start(d):stride(d):last;
    end
    data = data(idx{:});
end
