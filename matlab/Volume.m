classdef Volume < handle
    % Volume  A 3-D scalar grid for VolumeRender (emission, absorption, reflection, ...).
    %
    %   v = Volume(data) wraps the array DATA, indexed (x, y, z): size(data) is
    %   [nx ny nz] and data(i, j, k) is voxel (i-1, j-1, k-1) of the renderer.
    %   single is kept as it is; uint8 and uint16 are kept to save memory (the
    %   renderer samples every type in its stored units); logical and every other
    %   real numeric type are converted to single. DATA must be 3-D (nx x ny x nz
    %   with nz >= 2) or a scalar, the constant volume Volume(1): as with MATLAB's
    %   volshow, a 2-D array -- which includes nx x ny x 1, since MATLAB drops
    %   trailing singleton dimensions -- is an error, as are complex, sparse, empty,
    %   non-numeric and more-than-3-D data (volren:invalidArgument).
    %
    %   Volume is a handle class: assigning it to several VolumeRender properties
    %   (e.g. VolumeEmission and VolumeAbsorption) shares one volume, which the
    %   renderer stores on the device once. The data is passed to the renderer
    %   without a copy and is uploaded again only after Data changed: every
    %   assignment to Data -- whole (v.Data = x) or indexed (v.Data(mask) = 0,
    %   r.VolumeEmission.Data(k) = x) -- bumps v.Version.
    %
    %   Volume properties:
    %     Data    - the samples (x, y, z)
    %     Version - counts changes of Data (read-only)
    %
    %   Volume methods:
    %     resize    - trilinear resampling to a new size or by a scale factor
    %     size      - [nx ny nz]
    %     pad       - pad every dimension on both sides with a value
    %     mip       - maximum intensity projection along z (image rows = y)
    %     mean, max, min - statistics of Data
    %     grad      - central-difference gradient volumes [gx, gy, gz]
    %     normalize - linear mapping of [min, max] onto [newMin, newMax]
    %     threshold, union, intersect, subtract - Boolean mask volumes
    %
    %   Example:
    %     v = Volume(rand(80, 50, 50, 'single'));
    %     v.resize(0.5);          % now 40x25x25
    %     v.normalize(0, 1);
    %     m = v.threshold(0.5);   % 1 where v > 0.5, else 0
    %
    %   See also VolumeRender, LightSource, HenyeyGreenstein.

    properties
        % Data  The samples, indexed (x, y, z) -- single, uint8 or uint16.
        %   Every assignment (whole or indexed) bumps Version. For many small
        %   edits of a large volume, edit a copy and assign it once:
        %     d = v.Data; d(idx) = 0; v.Data = d;
        Data = single(0);
    end

    properties (SetAccess = private)
        % Version  Number of assignments to Data so far (read-only).
        Version = 0;
    end

    properties (SetAccess = private, Hidden = true)
        % Id  Identity of this volume for the renderer's caches (read-only).
        Id = uint64(0);
    end

    methods
        function this = Volume(data)
            % Volume  Create a volume from a 3-D real array (or a scalar), indexed (x, y, z).
            if nargin < 1
                error('volren:invalidArgument', ...
                      'Volume: data is missing; use Volume(data), e.g. Volume(1) for a constant');
            end
            this.Id = volren_mex('newId');
            this.Data = data;
        end

        function delete(this)
            % delete  Drop the renderer's view of this volume's data.
            try
                volren_mex('forget', this.Id);
            catch
                % The MEX file may be gone already (Octave shutting down).
            end
        end

        function set.Data(this, data)
            this.Data = Volume.checkedData(data, 'Data');
            this.Version = this.Version + 1;
        end

        function resize(this, newsize)
            % resize  Trilinear resampling of Data.
            %   v.resize([nx ny nz]) resamples to the given size; v.resize(s) with
            %   a scalar s > 0 scales every dimension: round(size*s), at least 1.
            %   Cell-centred linear interpolation with clamp-to-edge (SPEC §2, the
            %   renderer's own sampling), in C++. The class of Data is kept.
            if nargin < 2 || ~isnumeric(newsize) || ~isreal(newsize) || isempty(newsize) ...
                    || any(~isfinite(newsize(:))) || any(newsize(:) <= 0)
                error('volren:invalidArgument', ...
                      'Volume.resize: newsize must be a positive scale or [nx ny nz]');
            end
            if isscalar(newsize)
                dims = max(1, round(this.size() * double(newsize)));
            elseif numel(newsize) == 3 && all(newsize == round(newsize))
                dims = double(newsize(:)');
            else
                error('volren:invalidArgument', ...
                      ['Volume.resize: newsize must be a scalar scale or [nx ny nz], ', ...
                       '3 positive integers']);
            end
            if dims(3) == 1 && prod(dims) > 1
                error('volren:invalidArgument', ...
                      ['Volume.resize: the new size [%d %d %d] would be 2-D (nz = 1); a ', ...
                       'volume must be 3-D or a scalar'], dims);
            end
            this.Data = volren_mex('resize', this.Data, dims);
        end

        function s = size(this, dim)
            % size  [nx ny nz] of Data (always three values); size(v, d) gives one.
            s = [size(this.Data, 1), size(this.Data, 2), size(this.Data, 3)];
            if nargin > 1
                s = s(dim);
            end
        end

        function pad(this, padding, value)
            % pad  Pad every dimension by PADDING voxels on both sides with VALUE (default 0).
            %   v.pad(10, 0) turns an 80x50x50 volume into 100x70x70.
            if nargin < 3
                value = 0;
            end
            if ~isnumeric(padding) || ~isscalar(padding) || ~isreal(padding) ...
                    || padding < 0 || padding ~= round(padding)
                error('volren:invalidArgument', ...
                      'Volume.pad: padding must be a non-negative integer');
            end
            if ~(isnumeric(value) || islogical(value)) || ~isscalar(value) || ~isreal(value)
                error('volren:invalidArgument', 'Volume.pad: value must be a real scalar');
            end
            s = this.size();
            d = repmat(cast(value, class(this.Data)), s + 2 * padding);
            d(padding + (1:s(1)), padding + (1:s(2)), padding + (1:s(3))) = this.Data;
            this.Data = d;
        end

        function image = mip(this)
            % mip  Maximum intensity projection along z: an ny x nx image (rows = y).
            image = max(permute(this.Data, [2 1 3]), [], 3);
        end

        function value = mean(this)
            % mean  Mean of all samples (double).
            value = mean(double(this.Data(:)));
        end

        function value = max(this)
            % max  Largest sample.
            value = max(this.Data(:));
        end

        function value = min(this)
            % min  Smallest sample.
            value = min(this.Data(:));
        end

        function [gx, gy, gz] = grad(this, newsize)
            % grad  Gradient volumes by central differences.
            %   [gx, gy, gz] = v.grad() returns the derivatives along x, y and z
            %   (dimensions 1, 2, 3 of Data) as single Volumes: central differences
            %   inside, one-sided at the borders, as MATLAB's gradient computes them
            %   for unit spacing. Note the order: gradient(F) returns the derivative
            %   along columns (y) first; here gx is always the x (row index) one.
            %   [gx, gy, gz] = v.grad(newsize) resizes them as resize(newsize) does.
            %   Set them as VolumeGradientX/Y/Z to replace on-the-fly gradients.
            [dx, dy, dz] = volren_mex('grad', this.Data);
            gx = Volume(dx);
            gy = Volume(dy);
            gz = Volume(dz);
            if nargin > 1
                gx.resize(newsize);
                gy.resize(newsize);
                gz.resize(newsize);
            end
        end

        function normalize(this, newMin, newMax)
            % normalize  Map [min(Data), max(Data)] linearly onto [newMin, newMax].
            %   The result is single. A constant volume becomes newMin everywhere.
            if nargin < 3 || ~isnumeric(newMin) || ~isnumeric(newMax) || ~isscalar(newMin) ...
                    || ~isscalar(newMax) || ~isreal(newMin) || ~isreal(newMax) ...
                    || ~isfinite(newMin) || ~isfinite(newMax)
                error('volren:invalidArgument', ...
                      'Volume.normalize: newMin and newMax must be finite real scalars');
            end
            d = single(this.Data);
            lo = double(min(d(:)));
            hi = double(max(d(:)));
            if hi > lo
                d = (d - lo) * single((newMax - newMin) / (hi - lo)) + single(newMin);
            else
                d(:) = newMin;
            end
            this.Data = d;
        end

        function m = threshold(this, t)
            % threshold  Mask volume: 1 where Data > t, else 0 (single).
            if nargin < 2 || ~isnumeric(t) || ~isscalar(t) || ~isreal(t) || isnan(t)
                error('volren:invalidArgument', 'Volume.threshold: t must be a real scalar');
            end
            m = Volume(this.Data > t);
        end

        function m = union(a, b)
            % union  Mask volume: 1 where a or b is non-zero (Boolean OR of masks).
            [da, db] = Volume.maskOperands(a, b, 'union');
            m = Volume(da | db);
        end

        function m = intersect(a, b)
            % intersect  Mask volume: 1 where both a and b are non-zero (AND).
            [da, db] = Volume.maskOperands(a, b, 'intersect');
            m = Volume(da & db);
        end

        function m = subtract(a, b)
            % subtract  Mask volume: 1 where a is non-zero and b is zero (a AND NOT b).
            [da, db] = Volume.maskOperands(a, b, 'subtract');
            m = Volume(da & ~db);
        end
    end

    methods (Static, Hidden = true)
        function data = checkedData(data, name)
            % checkedData  Validate and convert an array for Data (see the class help).
            if isa(data, 'Volume')
                error('volren:invalidArgument', ...
                      '%s: got a Volume; pass its Data (or the Volume itself to VolumeRender)', ...
                      name);
            end
            if ~(isnumeric(data) || islogical(data))
                error('volren:invalidArgument', ...
                      '%s: must be a real numeric or logical array, got %s', ...
                      name, class(data));
            end
            if ~isreal(data)
                error('volren:invalidArgument', '%s: must be real, got complex values', name);
            end
            if issparse(data)
                error('volren:invalidArgument', '%s: must be a full array, got a sparse one', name);
            end
            if isempty(data)
                error('volren:invalidArgument', '%s: must not be empty', name);
            end
            if ndims(data) > 3
                error('volren:invalidArgument', ...
                      '%s: a volume must be 3-D (nx x ny x nz), got %d dimensions (%s)', ...
                      name, ndims(data), Volume.sizeText(data));
            end
            if ndims(data) < 3 && ~isscalar(data)
                % As volshow: MATLAB drops trailing singleton dimensions, so an nx x ny x 1
                % array is 2-D and refused too; a scalar is the constant volume Volume(1).
                error('volren:invalidArgument', ...
                      ['%s: a volume must be 3-D (nx x ny x nz with nz >= 2) or a scalar ', ...
                       '(a constant), got a 2-D %s array; for one slice, repeat it: ', ...
                       'cat(3, d, d)'], name, Volume.sizeText(data));
            end
            if ~(isa(data, 'single') || isa(data, 'uint8') || isa(data, 'uint16'))
                data = single(data);
            end
        end

        function s = sizeText(data)
            s = strjoin(arrayfun(@num2str, size(data), 'UniformOutput', false), 'x');
        end

        function [da, db] = maskOperands(a, b, op)
            if ~isa(a, 'Volume') || ~isa(b, 'Volume')
                error('volren:invalidArgument', 'Volume.%s: both operands must be Volumes', op);
            end
            if ~isequal(a.size(), b.size())
                error('volren:invalidArgument', ...
                      'Volume.%s: sizes differ ([%s] and [%s])', op, num2str(a.size()), ...
                      num2str(b.size()));
            end
            da = a.Data ~= 0;
            db = b.Data ~= 0;
        end
    end
end
