function write_raw_volume(file, data)
    % write_raw_volume  Write DATA (x fastest, its own class) as headerless little-endian samples.
    %   Independent of the toolbox: plain fwrite, as volren's raw reader expects (SPEC §14).
    precision = class(data);
    switch precision
        case 'single', p = 'float32';
        case 'uint8', p = 'uint8';
        case 'uint16', p = 'uint16';
        otherwise, error('volren:invalidArgument', 'write_raw_volume: %s', precision);
    end
    f = fopen(file, 'w', 'ieee-le');
    if f < 0
        error('volren:io', 'write_raw_volume: cannot open %s', file);
    end
    fwrite(f, data(:), p);
    fclose(f);
end
