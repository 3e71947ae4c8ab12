function value = h5readatt(filename, location, attname)
    % h5readatt  Read a numeric HDF5 attribute (the toolbox's replacement where it is missing).
    %
    %   value = h5readatt(filename, location, attname) returns the attribute
    %   ATTNAME of the dataset or group LOCATION as a double column vector, in
    %   stored order -- e.g. the element_size_um attribute of the case-study data,
    %   [z; y; x], which VolumeRender.ElementSizeUm takes as it is:
    %     render.ElementSizeUm = h5readatt(file, '/anatomy/average_brain', 'element_size_um');
    %
    %   Errors: volren:io (missing file, object or attribute), volren:unsupported
    %   (a non-numeric attribute).
    %
    %   See also h5read.
    if nargin < 3
        error('volren:invalidArgument', ...
              'h5readatt: expected h5readatt(filename, location, attname)');
    end
    value = volren_mex('h5readatt', filename, location, attname);
end
