function img = read_npy_image(file)
    % read_npy_image  Read an NPY file of '<f4' and shape (H, W, 4) into an H x W x 4 single array.
    %   A minimal reader written for the tests (independent of the toolbox and of volren's
    %   own NPY code): the 10-byte preamble, the header dict, then C-order float32 data.
    f = fopen(file, 'r', 'ieee-le');
    if f < 0
        error('volren:io', 'read_npy_image: cannot open %s', file);
    end
    cleanup = onCleanup(@() fclose(f));
    magic = fread(f, 6, 'uint8=>char')';
    if ~strcmp(magic, [char(147), 'NUMPY'])
        error('volren:io', 'read_npy_image: %s is not an NPY file', file);
    end
    version = fread(f, 2, 'uint8');
    if version(1) == 1
        headerLength = fread(f, 1, 'uint16');
    else
        headerLength = fread(f, 1, 'uint32');
    end
    header = fread(f, headerLength, 'uint8=>char')';
    if isempty(strfind(header, '''<f4''')) || ~isempty(strfind(header, 'True'))
        error('volren:io', 'read_npy_image: expected little-endian float32 in C order: %s', header);
    end
    tok = regexp(header, '''shape'':\s*\((\d+),\s*(\d+),\s*(\d+)\)', 'tokens', 'once');
    shape = reshape(str2double(tok), 1, []);
    data = fread(f, prod(shape), 'float32=>single');
    % C order: the last index runs fastest, so MATLAB sees it reversed.
    img = permute(reshape(data, fliplr(shape)), [3 2 1]);
end
