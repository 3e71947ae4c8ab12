classdef VolumeRender < handle
    % VolumeRender  Direct volume renderer with emission, absorption and reflection.
    %
    %   r = VolumeRender() creates a renderer; r = VolumeRender('Name', value, ...)
    %   also sets properties (e.g. VolumeRender('Backend', 'cpu')). Set the volumes,
    %   the camera and the lights, then call r.render(). It renders on the GPU
    %   (CUDA) when one is present and on the CPU otherwise (see Backend).
    %
    %   Conventions kept from the original VolumeRender toolbox:
    %   - Volume data is indexed (x, y, z): size(Data) = [nx ny nz].
    %   - ElementSizeUm and LightSource.Position are given in reversed order
    %     [z y x] -- the order of the HDF5 attribute element_size_um, which
    %     scripts pass straight through:
    %       r.ElementSizeUm = h5readatt(file, dataset, 'element_size_um');
    %       r.ElementSizeUm = [2 1 1];   % z spacing 2, y 1, x 1
    %   - RotationMatrix's columns are the camera axes in world (x, y, z); the
    %     eye sits at -DistanceToObject along the third column and looks along it:
    %       r.RotationMatrix = eye(3);   % look along +z, image rows along +y
    %   - The output image(row, col, :) is pixel (col-1, row-1) of the camera
    %     image (SPEC §3): rows grow along the camera's y axis, columns along x,
    %     so size(image) = [ImageResolution(2) ImageResolution(1) 3].
    %
    %   VolumeRender properties (defaults in brackets):
    %     FocalLength        - eye to image plane, image half-width = 1 [3]
    %     DistanceToObject   - eye to the volume's centre [6]
    %     OpacityThreshold   - early ray termination, in (0, 1] [0.95]
    %     LightSources       - 1xN LightSource, positions [z y x] [none]
    %     Color              - RGB material colour [1 1 1]
    %     FactorEmission     - emission multiplier [1]
    %     FactorReflection   - reflection multiplier [1]
    %     FactorAbsorption   - absorption multiplier [1]
    %     CameraXOffset      - stereo eye separation; 0 = mono [0]
    %     StereoOutput       - StereoRenderMode [StereoRenderMode.RedCyan]
    %     ElementSizeUm      - voxel spacing [z y x] [1 1 1]
    %     RotationMatrix     - camera axes as columns [eye(3)]
    %     ImageResolution    - [width height] in pixels [unset: [0 0]]
    %     VolumeEmission     - Volume (required) [false]
    %     VolumeAbsorption   - Volume (required; may be VolumeEmission) [false]
    %     VolumeReflection   - Volume [Volume(1)]
    %     VolumeGradientX/Y/Z - precomputed gradient Volumes, all three or none;
    %                          false = central differences on the fly [false]
    %     VolumeIllumination - lookup table Volume, e.g. HenyeyGreenstein(64);
    %                          false = no reflected light (warns) [false]
    %   Extensions beyond the original toolbox:
    %     Backend            - 'auto' | 'cuda' | 'cpu' ['auto']
    %     VolumeMask         - Volume; inside where it exceeds MaskThreshold [false]
    %     MaskThreshold      - [0.5]
    %     MaskFactorEmission, MaskFactorAbsorption, MaskFactorReflection -
    %                          multipliers inside the mask (a fade without
    %                          changing Data: SPEC §13) [1]
    %     AllowNonFinite     - NaN/Inf voxels warn instead of failing [false]
    %     ClipPlanes         - N x 4 clip planes [nx ny nz d] in world (x, y, z):
    %                          keeps dot(n/|n|, x) >= d, the side n points to [none]
    %     ClipBoxes          - N x 6 axis-aligned clip boxes [cx cy cz sx sy sz]
    %                          (centre, edge lengths): keeps the inside [none]
    %     ClipUnits          - 'box' (the box is [-b, b], b(1) = 1) or 'physical'
    %                          (ElementSizeUm units from the centre) ['box']
    %     RenderingStyle     - what each ray shows, volshow's names where they exist:
    %                          'VolumeRendering' (emission-absorption, SPEC),
    %                          'MaximumIntensityProjection', 'MinimumIntensityProjection',
    %                          'AverageIntensity', 'AttenuatedMaximumIntensityProjection',
    %                          'Isosurface' ['VolumeRendering'] (docs/modes.md)
    %     IsosurfaceValue    - 'Isosurface': level of FactorEmission * VolumeEmission [0.5]
    %     Attenuation        - 'AttenuatedMaximumIntensityProjection': attenuation per
    %                          unit of value per voxel length [1]
    %     Interpolation      - 'trilinear', 'cubic_bspline' or 'catmull_rom': the filter
    %                          VolumeEmission and VolumeAbsorption are sampled with
    %                          (values and gradients) ['trilinear'] (docs/interpolation.md)
    %     Channels           - further passes: a VolumeRender or a cell of them,
    %                          rendered with this one's camera and image [[]]
    %     PassCombine        - 'sum' | 'composite': how this pass and its Channels
    %                          make one image (docs/combine.md) ['sum']
    %     Colormap           - N x 3 RGB rows or a name ('viridis', 'magma', ...) [[]]
    %     Alphamap           - absorption per value: N values or N x 2 [t a] rows [[]]
    %     DataLimits         - [lo hi] window of VolumeEmission for both maps [[]]
    %     Shading            - reflected light: 'table' (IlluminationTable, the original
    %                          model), 'lambert', 'blinn_phong' or 'none' ['table']
    %                          (docs/shading.md)
    %     Headlight          - [r g b]: a light at the eye, added to LightSources [[]]
    %     Ambient, Diffuse, Specular, SpecularExponent
    %                        - 'blinn_phong' material k_a, k_d, k_s, shininess, as
    %                          MATLAB's material([ka kd ks n]) [0.1, 0.7, 0.2, 32]
    %
    %   VolumeRender methods:
    %     render               - render an image (H x W x 3 single)
    %     renderSequence       - render many frames in one call
    %     rotate               - RotationMatrix = RotationMatrix * Rx(a)*Ry(b)*Rz(c)
    %     syncVolumes          - make the volumes resident on the device now
    %     memInfo              - device memory and upload counters
    %     memClear             - free the device memory this renderer holds
    %     resetGradientVolumes - back to on-the-fly gradients
    %     normalizeImage       - (static) scale an image to [0, 1]
    %     normalizeSequence    - (static) scale an image sequence to [0, 1]
    %     renderSceneFile      - (static) render a JSON scene file: its animation,
    %                            variants and output options, or a movie file
    %
    %   Example:
    %     data = h5read(file, '/anatomy/average_brain');
    %     v = Volume(data);
    %     r = VolumeRender();
    %     r.VolumeEmission = v;  r.VolumeAbsorption = v;
    %     r.VolumeIllumination = Volume(HenyeyGreenstein(64));
    %     r.LightSources = LightSource([0, 15, -15], [1, 1, 1]);
    %     r.ElementSizeUm = h5readatt(file, '/anatomy/average_brain', 'element_size_um');
    %     r.ImageResolution = size(v.Data, [1 2]);
    %     r.rotate(90, 0, 0);
    %     img = VolumeRender.normalizeImage(r.render());
    %     imwrite(img, 'brain.png');
    %
    %   Errors have identifiers volren:invalidArgument, volren:outOfDeviceMemory,
    %   volren:outOfHostMemory, volren:io, volren:unsupported, volren:device and
    %   volren:internal; warnings volren:negativeAbsorption, volren:noReflectedLight,
    %   volren:nonfiniteVoxels (each once per renderer).
    %
    %   See also Volume, LightSource, StereoRenderMode, HenyeyGreenstein.

    properties
        % FocalLength  Distance eye -> image plane (the image spans [-1, 1] horizontally).
        FocalLength = 3.0;
        % DistanceToObject  Distance from the eye to the centre of the volume.
        DistanceToObject = 6.0;
        % OpacityThreshold  A ray stops once its opacity exceeds this, in (0, 1].
        OpacityThreshold = 0.95;
        % LightSources  1xN LightSource (positions [z y x]); empty = no lights.
        LightSources = LightSource();
        % Color  RGB colour of the material, 1x3.
        Color = [1, 1, 1];
        % FactorEmission  Multiplier of the emission samples.
        FactorEmission = 1.0;
        % FactorReflection  Multiplier of the reflection samples.
        FactorReflection = 1.0;
        % FactorAbsorption  Multiplier of the absorption samples.
        FactorAbsorption = 1.0;
        % CameraXOffset  Stereo eye separation (each eye moves by half); 0 = mono.
        CameraXOffset = 0;
        % StereoOutput  StereoRenderMode.RedCyan or StereoRenderMode.LeftRightHorizontal.
        StereoOutput = StereoRenderMode.RedCyan;
        % ElementSizeUm  Voxel spacing in reversed order [z y x], each > 0.
        ElementSizeUm = [1, 1, 1];
        % RotationMatrix  3x3; its columns are the camera axes in world (x, y, z).
        RotationMatrix = eye(3);
        % ImageResolution  [width height] of the rendered image in pixels.
        ImageResolution = [0, 0];

        % VolumeEmission  Volume emitting light; it also defines the box (required).
        VolumeEmission = false;
        % VolumeAbsorption  Volume absorbing light (required; often VolumeEmission).
        VolumeAbsorption = false;
        % VolumeReflection  Volume scaling the reflected light (default Volume(1)).
        VolumeReflection = false;
        % VolumeGradientX  Precomputed x gradient (with Y and Z), or false.
        VolumeGradientX = false;
        % VolumeGradientY  Precomputed y gradient (with X and Z), or false.
        VolumeGradientY = false;
        % VolumeGradientZ  Precomputed z gradient (with X and Y), or false.
        VolumeGradientZ = false;
        % VolumeIllumination  Illumination lookup table (Volume(HenyeyGreenstein(n))), or false.
        VolumeIllumination = false;

        % Backend  'auto' (CUDA when available, else CPU), 'cuda' or 'cpu'.
        Backend = 'auto';
        % VolumeMask  Volume marking a region (where it exceeds MaskThreshold), or false.
        VolumeMask = false;
        % MaskThreshold  Inside the mask where VolumeMask's sample exceeds this.
        MaskThreshold = 0.5;
        % MaskFactorEmission  Emission multiplier inside VolumeMask.
        MaskFactorEmission = 1.0;
        % MaskFactorAbsorption  Absorption multiplier inside VolumeMask.
        MaskFactorAbsorption = 1.0;
        % MaskFactorReflection  Reflection multiplier inside VolumeMask.
        MaskFactorReflection = 1.0;
        % AllowNonFinite  true: NaN/Inf voxels give a warning instead of an error.
        AllowNonFinite = false;

        % ClipPlanes  N x 4, one clip plane [nx ny nz d] per row, in world (x, y, z) order
        %   (not reversed like ElementSizeUm): keeps the points x with dot(n/|n|, x) >= d,
        %   the side the normal points to; d = 0 cuts through the centre. Only the
        %   intersection of all clip planes and boxes is rendered; samples outside it are
        %   never taken (docs/clipping.md). zeros(0, 4) = none.
        ClipPlanes = zeros(0, 4);
        % ClipBoxes  N x 6, one axis-aligned clip box [cx cy cz sx sy sz] per row: centre
        %   and edge lengths (each > 0) in world (x, y, z); keeps its inside. zeros(0, 6) = none.
        ClipBoxes = zeros(0, 6);
        % ClipUnits  Units of ClipPlanes and ClipBoxes: 'box' (world coordinates: the volume
        %   spans [-1, 1] along x, centred on 0) or 'physical' (ElementSizeUm units, measured
        %   from the volume's centre).
        ClipUnits = 'box';
        % RenderingStyle  What each ray shows (docs/modes.md), with value u =
        %   FactorEmission * VolumeEmission (MaskFactorEmission inside the mask):
        %   'VolumeRendering'                      emission-absorption compositing (SPEC)
        %   'MaximumIntensityProjection'           the largest u along the ray, times Color
        %   'MinimumIntensityProjection'           the smallest u along the ray, times Color
        %   'AverageIntensity'                     the mean u along the ray, times Color
        %   'AttenuatedMaximumIntensityProjection' the MIP with each sample dimmed by
        %                                          exp(-Attenuation * the values in front)
        %   'Isosurface'                           the first crossing of IsosurfaceValue,
        %                                          lit by LightSources (flat without)
        RenderingStyle = 'VolumeRendering';
        % IsosurfaceValue  Level of u drawn by RenderingStyle 'Isosurface' (finite).
        IsosurfaceValue = 0.5;
        % Attenuation  >= 0; how fast 'AttenuatedMaximumIntensityProjection' dims samples
        %   behind bright ones (per unit of value per voxel length; 0 = the plain MIP).
        Attenuation = 1.0;
        % Interpolation  The filter VolumeEmission and VolumeAbsorption are sampled with
        %   between voxel centres, for the values and the gradient (docs/interpolation.md):
        %   'trilinear'      the SPEC's 8-voxel filter (default, fastest)
        %   'cubic_bspline'  the cubic B-spline through the voxel values (smooth, C2 shading)
        %   'catmull_rom'    the Catmull-Rom cubic (sharper, C1, no extra memory)
        Interpolation = 'trilinear';
        % Channels  Further passes rendered with this one: a VolumeRender or a 1xN cell of
        %   them (in MATLAB also a VolumeRender array). Each gives its volumes, factors, colour, mask, opacity threshold,
        %   element size and lights; this object gives the camera, ImageResolution, stereo
        %   settings and Backend, and a channel's own Channels are not used. [] = none.
        Channels = [];
        % PassCombine  How this pass and its Channels make one image: 'sum' (each rendered on
        %   its own and added, as the original toolbox's scripts add images) or 'composite'
        %   (one ray march through all of them: absorptions add, colours mix by absorption,
        %   so a channel in front hides what lies behind it; docs/combine.md).
        PassCombine = 'sum';
    end

    % Transfer functions (docs/transfer.md): colour and absorption from the emission value,
    % measured as t in [0, 1] through DataLimits (or the emission volume's automatic window).
    properties
        % Colormap  Colour per value t: an N x 3 matrix of RGB rows (N >= 2, spread evenly over
        %   [0, 1], as MATLAB's colormap arrays), or a built-in name: 'grey' ('gray'),
        %   'viridis', 'magma', 'inferno', 'plasma', 'cividis', 'green', 'magenta', 'cyan',
        %   'red', 'blue', 'yellow', 'fire'. It replaces the role of Color (which still
        %   multiplies) for emission and reflected light. [] = no colormap.
        Colormap = [];
        % Alphamap  Absorption per value t, replacing VolumeAbsorption's samples: a vector of
        %   N >= 2 values >= 0 spread evenly over [0, 1] (as MATLAB's alphamap), or an N x 2
        %   matrix of [t absorption] rows with t increasing in [0, 1]. FactorAbsorption still
        %   multiplies. [] = the absorption volume.
        Alphamap = [];
        % DataLimits  [lo hi]: the window of VolumeEmission, t = clamp((v - lo)/(hi - lo), 0, 1)
        %   (in every role that volume fills). [] = no window; the colormap and alphamap then
        %   use the emission volume's automatic window (0.5th to 99.5th percentile).
        DataLimits = [];
        % Shading  How a sample reflects light (docs/shading.md), with the normal
        %   n = -grad/|grad| of VolumeEmission, L towards each light, V towards the eye:
        %   'table'        the original toolbox's model: IlluminationTable looked up by the
        %                  angles between n, L and V (no reflected light without a table)
        %   'lambert'      sum over lights of Color_l * |n . L| * Color (two-sided)
        %   'blinn_phong'  (Ambient + sum Color_l * Diffuse * |n . L|) * Color
        %                  + sum Color_l * Specular * max(0, n . H)^SpecularExponent,
        %                  H = (L + V)/|L + V|: white highlights
        %   'none'         no reflected light: emission only
        %   Each is times FactorReflection * VolumeReflection, added to the emission.
        Shading = 'table';
        % Headlight  [r g b] colour of a light at the eye, added to LightSources and used by
        %   every model but 'none'. [] = no headlight.
        Headlight = [];
        % Ambient  'blinn_phong': ambient coefficient k_a >= 0 (lights even where the
        %   gradient is 0).
        Ambient = 0.1;
        % Diffuse  'blinn_phong': diffuse coefficient k_d >= 0.
        Diffuse = 0.7;
        % Specular  'blinn_phong': specular coefficient k_s >= 0 (highlights not times Color).
        Specular = 0.2;
        % SpecularExponent  'blinn_phong': shininess >= 1; larger is a smaller highlight.
        SpecularExponent = 32;
    end

    properties (SetAccess = private, Hidden = true)
        % Handle  The MEX renderer (uint64; 0 = not created yet).
        Handle = uint64(0);
    end

    methods
        function this = VolumeRender(varargin)
            % VolumeRender  Create a renderer; optional 'Name', value pairs set properties.
            this.VolumeReflection = Volume(1);
            if mod(numel(varargin), 2) ~= 0
                error('volren:invalidArgument', ...
                      'VolumeRender: expected Name, Value pairs, got %d arguments', ...
                      numel(varargin));
            end
            for k = 1:2:numel(varargin)
                name = varargin{k};
                if ~ischar(name) || ~isprop(this, name)
                    error('volren:invalidArgument', 'VolumeRender: unknown property %s', ...
                          VolumeRender.describe(name));
                end
                this.(name) = varargin{k + 1};
            end
        end

        function delete(this)
            % delete  Free the renderer and everything it holds on the device.
            if this.Handle ~= 0
                h = this.Handle;
                this.Handle = uint64(0);
                try
                    volren_mex('delete', h);
                catch
                    % The MEX file may be gone already (Octave shutting down).
                end
            end
        end

        function rotate(this, alpha, beta, gamma)
            % rotate  Turn the camera: RotationMatrix = RotationMatrix * Rx(a)*Ry(b)*Rz(c).
            %   Angles in degrees. Rx = [1 0 0; 0 c -s; 0 s c], Ry = [c 0 s; 0 1 0; -s 0 c],
            %   Rz = [c -s 0; s c 0; 0 0 1]. r.rotate(0, 10, 0) turns the view by 10
            %   degrees about the camera's y axis (a turntable step).
            if nargin < 4
                error('volren:invalidArgument', ...
                      'VolumeRender.rotate: expected rotate(alpha, beta, gamma)');
            end
            angles = [VolumeRender.realScalar(alpha, 'rotate alpha'), ...
                      VolumeRender.realScalar(beta, 'rotate beta'), ...
                      VolumeRender.realScalar(gamma, 'rotate gamma')];
            this.RotationMatrix = this.RotationMatrix * VolumeRender.rotationFromAngles(angles);
        end

        function [image, alpha] = render(this)
            % render  Render the scene: an H x W x 3 single image, linear and unnormalized.
            %   [image, alpha] = r.render() also returns the opacity (H x W).
            %   With CameraXOffset ~= 0 it renders both eyes (SPEC §8) and combines them
            %   as StereoOutput says: RedCyan gives H x W x 3, LeftRightHorizontal H x 2W x 3.
            %   Scale the result for display with VolumeRender.normalizeImage.
            [cfg, ids, versions, data] = this.sceneCall(this.RotationMatrix, 1);
            h = this.rendererHandle();
            if nargout > 1
                [image, alpha] = volren_mex('render', h, cfg, ids, versions, data{:});
            else
                image = volren_mex('render', h, cfg, ids, versions, data{:});
            end
        end

        function [sequence, alpha] = renderSequence(this, n, angles, varargin)
            % renderSequence  Render N frames in one call: H x W x 3 x N single.
            %   seq = r.renderSequence(n, [a b c]) renders frame 1 with the current
            %   RotationMatrix, then rotates by rotate(a, b, c) before each next frame --
            %   the usual turntable loop, without a call per frame. ANGLES may also be
            %   n x 3 (one rotation after each frame). Afterwards RotationMatrix is where
            %   the loop would have left it (rotated n times).
            %   Name, value pairs with one value per frame (or one for all):
            %     'FactorEmission', 'FactorAbsorption', 'FactorReflection',
            %     'MaskFactorEmission', 'MaskFactorAbsorption', 'MaskFactorReflection'
            %   e.g. r.renderSequence(180, [0 5 0], 'MaskFactorEmission', linspace(1, 0.2, 180)).
            if nargin < 2
                error('volren:invalidArgument', 'VolumeRender.renderSequence: n is missing');
            end
            if ~isnumeric(n) || ~isscalar(n) || ~isreal(n) || n < 1 || n ~= round(n)
                error('volren:invalidArgument', ...
                      'VolumeRender.renderSequence: n must be a positive integer');
            end
            if nargin < 3
                angles = [0, 0, 0];
            end
            if ~isnumeric(angles) || ~isreal(angles) || size(angles, 2) ~= 3 ...
                    || ~(size(angles, 1) == 1 || size(angles, 1) == n) || any(~isfinite(angles(:)))
                error('volren:invalidArgument', ...
                      'VolumeRender.renderSequence: angles must be finite, 1x3 or %dx3', n);
            end
            if mod(numel(varargin), 2) ~= 0
                error('volren:invalidArgument', ...
                      'VolumeRender.renderSequence: expected Name, Value pairs');
            end
            factors = repmat([this.FactorEmission, this.FactorAbsorption, ...
                              this.FactorReflection], n, 1);
            maskFactors = repmat([this.MaskFactorEmission, this.MaskFactorAbsorption, ...
                                  this.MaskFactorReflection], n, 1);
            names = {'FactorEmission', 'FactorAbsorption', 'FactorReflection'};
            maskNames = {'MaskFactorEmission', 'MaskFactorAbsorption', 'MaskFactorReflection'};
            for k = 1:2:numel(varargin)
                name = varargin{k};
                value = varargin{k + 1};
                if ~ischar(name)
                    error('volren:invalidArgument', ...
                          'VolumeRender.renderSequence: names must be text');
                end
                if ~isnumeric(value) || ~isreal(value) ...
                        || ~(numel(value) == 1 || numel(value) == n) ...
                        || any(~isfinite(value(:)))
                    error('volren:invalidArgument', ...
                          'VolumeRender.renderSequence: %s must be finite, one value or %d', ...
                          name, n);
                end
                column = double(value(:)) .* ones(n, 1);
                i = find(strcmp(name, names));
                j = find(strcmp(name, maskNames));
                if ~isempty(i)
                    factors(:, i) = column;
                elseif ~isempty(j)
                    maskFactors(:, j) = column;
                else
                    error('volren:invalidArgument', ...
                          'VolumeRender.renderSequence: unknown option %s', name);
                end
            end
            rotations = zeros(3, 3, n);
            R = this.RotationMatrix;
            for k = 1:n
                rotations(:, :, k) = R;
                R = R * VolumeRender.rotationFromAngles(angles(min(k, size(angles, 1)), :));
            end
            [cfg, ids, versions, data] = this.sceneCall(rotations, n);
            cfg.factors = factors;
            cfg.maskFactors = maskFactors;
            h = this.rendererHandle();
            if nargout > 1
                [sequence, alpha] = volren_mex('render', h, cfg, ids, versions, data{:});
            else
                sequence = volren_mex('render', h, cfg, ids, versions, data{:});
            end
            this.RotationMatrix = R;
        end

        function syncVolumes(this)
            % syncVolumes  Make every volume of the scene resident on the device now.
            %   render() does this itself (uploading only volumes that changed); call
            %   it to move the upload out of a timed loop. It validates the scene.
            [cfg, ids, versions, data] = this.sceneCall(this.RotationMatrix, 1);
            cfg.width = 1;
            cfg.height = 1;
            cfg.xOffset = 0;
            volren_mex('render', this.rendererHandle(), cfg, ids, versions, data{:});
        end

        function info = memInfo(this)
            % memInfo  Device memory of this renderer and its upload counters.
            %   r.memInfo() prints a report; s = r.memInfo() returns a struct with
            %   backend, device, uploadCount, uploadBytes, residentBytes, bufferBytes,
            %   deviceFreeBytes, deviceTotalBytes, volumes (id, version, dims, type,
            %   bytes, roles), volumeUpdates (volumes rendered at a new version -- the
            %   re-uploads a GPU makes; counted on the CPU backend too), frames,
            %   borrows, marks and cachedVolumes (the toolbox's views of Volume data:
            %   made, marked changed, held).
            s = volren_mex('memInfo', this.rendererHandle());
            if nargout > 0
                info = s;
                return;
            end
            fprintf('volren %s backend (%s)\n', s.backend, s.device);
            fprintf('  resident: %d volumes, %s (buffers %s)\n', numel(s.volumes), ...
                    VolumeRender.bytesText(s.residentBytes), VolumeRender.bytesText(s.bufferBytes));
            if s.deviceTotalBytes > 0
                fprintf('  device memory: %s free of %s\n', ...
                        VolumeRender.bytesText(s.deviceFreeBytes), ...
                        VolumeRender.bytesText(s.deviceTotalBytes));
            end
            fprintf('  uploads: %d (%s); volume updates: %d; frames: %d\n', s.uploadCount, ...
                    VolumeRender.bytesText(s.uploadBytes), s.volumeUpdates, s.frames);
            for k = 1:numel(s.volumes)
                v = s.volumes(k);
                fprintf('  [%d] %dx%dx%d %s, %s: %s\n', k, v.dims, v.type, ...
                        VolumeRender.bytesText(v.bytes), strjoin(v.roles, ', '));
            end
        end

        function memClear(this)
            % memClear  Free all device memory this renderer holds; it stays usable.
            if this.Handle ~= 0
                volren_mex('memClear', this.Handle);
            end
        end

        function resetGradientVolumes(this)
            % resetGradientVolumes  Drop VolumeGradientX/Y/Z: gradients on the fly again.
            this.VolumeGradientX = false;
            this.VolumeGradientY = false;
            this.VolumeGradientZ = false;
        end
    end

    % Property validation: Octave ignores size/class declarations in properties
    % blocks, so every rule is checked here, when the property is assigned, with the
    % property's name in the error; a failed assignment leaves the property as it was.
    % Rules the library states (camera values) are asked of it ('check'), and what only
    % render() can tell (image size limits, voxel values) names the property too.
    methods
        function set.FocalLength(this, v)
            v = VolumeRender.realScalar(v, 'FocalLength');
            volren_mex('check', 'FocalLength', v);   % the library's rule: in (0, 1e18]
            this.FocalLength = v;
        end

        function set.DistanceToObject(this, v)
            v = VolumeRender.realScalar(v, 'DistanceToObject');
            volren_mex('check', 'DistanceToObject', v);
            this.DistanceToObject = v;
        end

        function set.OpacityThreshold(this, v)
            v = VolumeRender.realScalar(v, 'OpacityThreshold');
            if v <= 0 || v > 1
                error('volren:invalidArgument', 'OpacityThreshold must be in (0, 1], got %g', v);
            end
            this.OpacityThreshold = v;
        end

        function set.LightSources(this, v)
            if isa(v, 'LightSource')
                this.LightSources = v;
            elseif (isnumeric(v) && isempty(v)) || (islogical(v) && isscalar(v) && ~v)
                this.LightSources = LightSource();
            else
                error('volren:invalidArgument', ...
                      'LightSources must be a 1xN vector of LightSource, got %s', class(v));
            end
        end

        function set.Color(this, v)
            this.Color = VolumeRender.realVector3(v, 'Color');
        end

        function set.FactorEmission(this, v)
            this.FactorEmission = VolumeRender.realScalar(v, 'FactorEmission');
        end

        function set.FactorReflection(this, v)
            this.FactorReflection = VolumeRender.realScalar(v, 'FactorReflection');
        end

        function set.FactorAbsorption(this, v)
            this.FactorAbsorption = VolumeRender.realScalar(v, 'FactorAbsorption');
        end

        function set.CameraXOffset(this, v)
            v = VolumeRender.realScalar(v, 'CameraXOffset');
            volren_mex('check', 'CameraXOffset', v);   % the stereo rule: >= 0
            this.CameraXOffset = v;
        end

        function set.StereoOutput(this, v)
            if isa(v, 'StereoRenderMode')
                this.StereoOutput = v;
            elseif ischar(v) && any(strcmp(v, {'RedCyan', 'red-cyan'}))
                this.StereoOutput = StereoRenderMode.RedCyan;
            elseif ischar(v) && any(strcmp(v, {'LeftRightHorizontal', 'left-right-horizontal'}))
                this.StereoOutput = StereoRenderMode.LeftRightHorizontal;
            else
                error('volren:invalidArgument', ...
                      ['StereoOutput must be StereoRenderMode.RedCyan or ', ...
                       'StereoRenderMode.LeftRightHorizontal']);
            end
        end

        function set.Colormap(this, v)
            if ischar(v)
                this.Colormap = v;   % the name is checked by the library when rendering
                return;
            end
            if ~isempty(v) && (~isnumeric(v) || ~isreal(v) || size(v, 2) ~= 3 || size(v, 1) < 2 ...
                               || ndims(v) ~= 2 || any(~isfinite(v(:))) || any(v(:) < 0))
                error('volren:invalidArgument', ...
                      'Colormap must be a name or an N x 3 matrix (N >= 2) of finite RGB >= 0');
            end
            this.Colormap = double(v);
        end

        function set.Alphamap(this, v)
            if ~isempty(v)
                ok = isnumeric(v) && isreal(v) && ndims(v) == 2 && all(isfinite(v(:))) && ...
                     ((isvector(v) && numel(v) >= 2) || (size(v, 2) == 2 && size(v, 1) >= 2));
                rows = ok && size(v, 1) >= 2 && size(v, 2) == 2;
                if rows && (any(v(:, 1) > 1) || any(diff(v(:, 1)) <= 0))
                    ok = false;   % [t absorption] rows need increasing t in [0, 1]
                end
                if ~ok || any(v(:) < 0)
                    error('volren:invalidArgument', ...
                          ['Alphamap must be a vector of N >= 2 finite values >= 0 or an ', ...
                           'N x 2 matrix of [t absorption] rows, t increasing in [0, 1]']);
                end
            end
            this.Alphamap = double(v);
        end

        function set.Shading(this, v)
            names = {'table', 'lambert', 'blinn_phong', 'none'};
            if ~(ischar(v) || (isstring(v) && isscalar(v))) || ~any(strcmp(char(v), names))
                error('volren:invalidArgument', ...
                      'Shading must be one of ''table'', ''lambert'', ''blinn_phong'', ''none''');
            end
            this.Shading = char(v);
        end

        function set.Headlight(this, v)
            if ~isempty(v) && (~isnumeric(v) || numel(v) ~= 3 || ~isreal(v) || any(~isfinite(v)))
                error('volren:invalidArgument', 'Headlight must be a finite [r g b] colour, or []');
            end
            this.Headlight = double(v(:)');
        end

        function set.Ambient(this, v)
            v = VolumeRender.realScalar(v, 'Ambient');
            if ~(v >= 0)
                error('volren:invalidArgument', 'Ambient must be >= 0, got %g', v);
            end
            this.Ambient = v;
        end

        function set.Diffuse(this, v)
            v = VolumeRender.realScalar(v, 'Diffuse');
            if ~(v >= 0)
                error('volren:invalidArgument', 'Diffuse must be >= 0, got %g', v);
            end
            this.Diffuse = v;
        end

        function set.Specular(this, v)
            v = VolumeRender.realScalar(v, 'Specular');
            if ~(v >= 0)
                error('volren:invalidArgument', 'Specular must be >= 0, got %g', v);
            end
            this.Specular = v;
        end

        function set.SpecularExponent(this, v)
            v = VolumeRender.realScalar(v, 'SpecularExponent');
            if ~(v >= 1)
                error('volren:invalidArgument', 'SpecularExponent must be >= 1, got %g', v);
            end
            this.SpecularExponent = v;
        end

        function set.DataLimits(this, v)
            if ~isempty(v) && (~isnumeric(v) || numel(v) ~= 2 || any(~isfinite(v)) || ~(v(1) < v(2)))
                error('volren:invalidArgument', 'DataLimits must be [lo hi] with lo < hi, or []');
            end
            this.DataLimits = double(v(:)');
        end

        function set.ElementSizeUm(this, v)
            v = VolumeRender.realVector3(v, 'ElementSizeUm');
            if any(v <= 0)
                error('volren:invalidArgument', 'ElementSizeUm must be > 0, got [%s]', num2str(v));
            end
            this.ElementSizeUm = v;
        end

        function set.RotationMatrix(this, v)
            if ~isnumeric(v) || ~isreal(v) || ~isequal(size(v), [3 3]) || any(~isfinite(v(:)))
                error('volren:invalidArgument', 'RotationMatrix must be a finite real 3x3 matrix');
            end
            volren_mex('check', 'RotationMatrix', double(v));   % orthonormal columns
            this.RotationMatrix = double(v);
        end

        function set.ImageResolution(this, v)
            if ~isnumeric(v) || ~isreal(v) || numel(v) ~= 2 || any(~isfinite(v(:))) ...
                    || any(v(:) < 0) || any(v(:) ~= round(v(:)))
                error('volren:invalidArgument', ...
                      'ImageResolution must be [width height], two positive integers');
            end
            this.ImageResolution = double(v(:)');
        end

        function set.VolumeEmission(this, v)
            this.VolumeEmission = VolumeRender.volumeOrNone(v, 'VolumeEmission', true);
        end

        function set.VolumeAbsorption(this, v)
            this.VolumeAbsorption = VolumeRender.volumeOrNone(v, 'VolumeAbsorption', true);
        end

        function set.VolumeReflection(this, v)
            this.VolumeReflection = VolumeRender.volumeOrNone(v, 'VolumeReflection', false);
        end

        function set.VolumeGradientX(this, v)
            this.VolumeGradientX = VolumeRender.volumeOrNone(v, 'VolumeGradientX', true);
        end

        function set.VolumeGradientY(this, v)
            this.VolumeGradientY = VolumeRender.volumeOrNone(v, 'VolumeGradientY', true);
        end

        function set.VolumeGradientZ(this, v)
            this.VolumeGradientZ = VolumeRender.volumeOrNone(v, 'VolumeGradientZ', true);
        end

        function set.VolumeIllumination(this, v)
            this.VolumeIllumination = VolumeRender.volumeOrNone(v, 'VolumeIllumination', true);
        end

        function set.VolumeMask(this, v)
            this.VolumeMask = VolumeRender.volumeOrNone(v, 'VolumeMask', true);
        end

        function set.MaskThreshold(this, v)
            this.MaskThreshold = VolumeRender.realScalar(v, 'MaskThreshold');
        end

        function set.MaskFactorEmission(this, v)
            this.MaskFactorEmission = VolumeRender.realScalar(v, 'MaskFactorEmission');
        end

        function set.MaskFactorAbsorption(this, v)
            this.MaskFactorAbsorption = VolumeRender.realScalar(v, 'MaskFactorAbsorption');
        end

        function set.MaskFactorReflection(this, v)
            this.MaskFactorReflection = VolumeRender.realScalar(v, 'MaskFactorReflection');
        end

        function set.ClipPlanes(this, v)
            v = VolumeRender.clipRows(v, 4, 'ClipPlanes');
            volren_mex('check', 'ClipPlanes', v);   % the library's rules: normals not zero
            this.ClipPlanes = v;
        end

        function set.ClipBoxes(this, v)
            v = VolumeRender.clipRows(v, 6, 'ClipBoxes');
            volren_mex('check', 'ClipBoxes', v);    % sizes > 0
            this.ClipBoxes = v;
        end

        function set.ClipUnits(this, v)
            if ~ischar(v) || ~any(strcmp(v, {'box', 'physical'}))
                error('volren:invalidArgument', 'ClipUnits must be ''box'' or ''physical''');
            end
            this.ClipUnits = v;
        end

        function set.AllowNonFinite(this, v)
            if ~(islogical(v) || isnumeric(v)) || ~isscalar(v) || ~isreal(v) || isnan(v)
                error('volren:invalidArgument', 'AllowNonFinite must be true or false');
            end
            this.AllowNonFinite = logical(v);
        end

        function set.RenderingStyle(this, v)
            VolumeRender.modeName(v);  % errors for a name that is not a style
            this.RenderingStyle = char(v);
        end

        function set.Interpolation(this, v)
            names = {'trilinear', 'cubic_bspline', 'catmull_rom'};
            if ~ischar(v) || ~any(strcmp(v, names))
                error('volren:invalidArgument', ...
                      'Interpolation must be one of ''trilinear'', ''cubic_bspline'', ''catmull_rom''');
            end
            this.Interpolation = v;
        end

        function set.IsosurfaceValue(this, v)
            this.IsosurfaceValue = VolumeRender.realScalar(v, 'IsosurfaceValue');
        end

        function set.Attenuation(this, v)
            v = VolumeRender.realScalar(v, 'Attenuation');
            if ~(v >= 0)
                error('volren:invalidArgument', 'Attenuation must be >= 0, got %g', v);
            end
            this.Attenuation = v;
        end

        function set.Channels(this, v)
            if isempty(v)
                v = [];
            elseif iscell(v)
                if ~all(cellfun(@(c) isa(c, 'VolumeRender') && isscalar(c), v))
                    error('volren:invalidArgument', ...
                          'Channels must be VolumeRender objects (an array or a cell of them)');
                end
            elseif ~isa(v, 'VolumeRender')
                error('volren:invalidArgument', ...
                      'Channels must be VolumeRender objects (an array or a cell of them)');
            end
            this.Channels = v;
        end

        function set.PassCombine(this, v)
            if ~ischar(v) || ~any(strcmp(v, {'sum', 'composite'}))
                error('volren:invalidArgument', 'PassCombine must be ''sum'' or ''composite''');
            end
            this.PassCombine = v;
        end

        function set.Backend(this, v)
            if ~ischar(v) || ~any(strcmp(v, {'auto', 'cuda', 'cpu'}))
                error('volren:invalidArgument', 'Backend must be ''auto'', ''cuda'' or ''cpu''');
            end
            if ~strcmp(v, this.Backend) && this.Handle ~= 0
                % A new backend needs a new renderer; made at the next render().
                h = this.Handle;
                this.Handle = uint64(0);
                volren_mex('delete', h);
            end
            this.Backend = v;
        end
    end

    methods (Access = protected)
        function h = rendererHandle(this)
            % rendererHandle  The MEX renderer, created on first use.
            if this.Handle == 0
                this.Handle = volren_mex('new', this.Backend);
            end
            h = this.Handle;
        end

        function [cfg, ids, versions, data] = sceneCall(this, rotations, frames, asChannel)
            % sceneCall  The arguments of volren_mex('render'): every convention of the
            %   toolbox is applied here ([z y x] -> (x, y, z)), so the MEX sees world values.
            %   asChannel: the pass fields only (no image size needed), for cfg.channels.
            if nargin < 4
                asChannel = false;
            end
            if ~isa(this.VolumeEmission, 'Volume')
                error('volren:invalidArgument', 'VolumeEmission is not set: assign a Volume');
            end
            if ~isa(this.VolumeAbsorption, 'Volume')
                error('volren:invalidArgument', ...
                      'VolumeAbsorption is not set: assign a Volume (it may be VolumeEmission)');
            end
            gradients = {this.VolumeGradientX, this.VolumeGradientY, this.VolumeGradientZ};
            given = cellfun(@(g) isa(g, 'Volume'), gradients);
            if any(given) && ~all(given)
                names = {'VolumeGradientX', 'VolumeGradientY', 'VolumeGradientZ'};
                error('volren:invalidArgument', ...
                      'VolumeGradientX/Y/Z must be set all three or none; missing: %s', ...
                      strjoin(names(~given), ', '));
            end
            if ~asChannel && any(this.ImageResolution < 1)
                error('volren:invalidArgument', ...
                      ['ImageResolution is not set: assign [width height], ', ...
                       'e.g. size(v.Data, [1 2])']);
            end
            roles = {'emission', 'absorption', 'reflection', 'gradientX', 'gradientY', ...
                     'gradientZ', 'illumination', 'mask'};
            volumes = {this.VolumeEmission, this.VolumeAbsorption, this.VolumeReflection, ...
                       gradients{:}, this.VolumeIllumination, this.VolumeMask};
            ids = zeros(0, 1, 'uint64');
            versions = zeros(0, 1);
            data = {};
            cfg = struct();
            for k = 1:numel(roles)
                v = volumes{k};
                index = 0;
                if isa(v, 'Volume')
                    index = find(ids == v.Id, 1);
                    if isempty(index)
                        ids(end + 1, 1) = v.Id;
                        versions(end + 1, 1) = v.Version;
                        data{end + 1} = v.Data;
                        index = numel(ids);
                    end
                end
                cfg.(roles{k}) = index;
            end
            cfg.width = this.ImageResolution(1);
            cfg.height = this.ImageResolution(2);
            cfg.focalLength = this.FocalLength;
            cfg.distance = this.DistanceToObject;
            cfg.xOffset = this.CameraXOffset;
            if this.StereoOutput == StereoRenderMode.LeftRightHorizontal
                cfg.stereo = 'sideBySide';
            else
                cfg.stereo = 'anaglyph';
            end
            cfg.rotations = rotations;
            cfg.factors = [this.FactorEmission, this.FactorAbsorption, this.FactorReflection];
            cfg.maskFactors = [this.MaskFactorEmission, this.MaskFactorAbsorption, ...
                               this.MaskFactorReflection];
            cfg.maskThreshold = this.MaskThreshold;
            cfg.color = this.Color;
            cfg.opacityThreshold = this.OpacityThreshold;
            cfg.elementSize = fliplr(this.ElementSizeUm);   % [z y x] -> (x, y, z)
            lights = this.LightSources;
            if isempty(lights)
                cfg.lights = zeros(0, 6);
            else
                cfg.lights = [fliplr(lights.Position), lights.Color];  % [z y x] -> (x, y, z)
            end
            cfg.allowNonFinite = double(this.AllowNonFinite);
            cfg.clipPlanes = this.ClipPlanes;
            cfg.clipBoxes = this.ClipBoxes;
            cfg.clipUnits = this.ClipUnits;
            cfg.mode = VolumeRender.modeName(this.RenderingStyle);
            cfg.isoLevel = this.IsosurfaceValue;
            cfg.attenuation = this.Attenuation;
            cfg.interpolation = this.Interpolation;
            cfg.shading = this.Shading;
            cfg.material = [this.Ambient, this.Diffuse, this.Specular, this.SpecularExponent];
            if ~isempty(this.Headlight)
                cfg.headlight = this.Headlight;
            end
            cfg.step = 0;
            % Transfer functions: evenly spread rows become [position ...] points.
            if ischar(this.Colormap)
                cfg.colormap = this.Colormap;
            elseif ~isempty(this.Colormap)
                n = size(this.Colormap, 1);
                cfg.colormap = [linspace(0, 1, n)', this.Colormap];
            end
            if size(this.Alphamap, 1) >= 2 && size(this.Alphamap, 2) == 2
                cfg.opacity = this.Alphamap;   % [t absorption] rows
            elseif ~isempty(this.Alphamap)
                n = numel(this.Alphamap);
                cfg.opacity = [linspace(0, 1, n)', this.Alphamap(:)];
            end
            if frames ~= size(rotations, 3)
                error('volren:internal', 'VolumeRender: %d rotations for %d frames', ...
                      size(rotations, 3), frames);
            end
            if asChannel
                return;
            end
            cfg.combine = this.PassCombine;
            channels = this.Channels;
            if isempty(channels)
                channels = {};
            elseif ~iscell(channels)
                if isscalar(channels)
                    channels = {channels};
                else
                    list = cell(1, numel(channels));
                    for c = 1:numel(channels)
                        list{c} = channels(c);
                    end
                    channels = list;
                end
            end
            cfg.channels = cell(1, numel(channels));
            for c = 1:numel(channels)
                try
                    [ccfg, cids, cversions, cdata] = channels{c}.sceneCall(rotations, frames, true);
                catch err
                    error(err.identifier, 'Channels(%d).%s', c, err.message);
                end
                % The channel's volume indices into this call's one list of volumes.
                for k = 1:numel(roles)
                    index = ccfg.(roles{k});
                    if index == 0
                        continue;
                    end
                    at = find(ids == cids(index), 1);
                    if isempty(at)
                        ids(end + 1, 1) = cids(index);
                        versions(end + 1, 1) = cversions(index);
                        data{end + 1} = cdata{index};
                        at = numel(ids);
                    end
                    ccfg.(roles{k}) = at;
                end
                cfg.channels{c} = ccfg;
            end
            % DataLimits: the window of each pass's emission volume, one per volume of the call.
            windows = cell(1, numel(ids));
            passes = [{this}, channels];
            emissions = [cfg.emission, cellfun(@(c) c.emission, cfg.channels)];
            for k = 1:numel(passes)
                limits = passes{k}.DataLimits;
                if isempty(limits)
                    continue;
                end
                at = emissions(k);
                if ~isempty(windows{at}) && ~isequal(windows{at}, limits)
                    error('volren:invalidArgument', ...
                          ['Channels(%d).DataLimits: its VolumeEmission is also an earlier ', ...
                           'pass''s, with other DataLimits'], k - 1);
                end
                windows{at} = limits;
            end
            if any(~cellfun(@isempty, windows))
                cfg.windows = windows;
            end
        end
    end

    methods (Static, Access = private)
        function name = modeName(style)
            % modeName  The library's mode name (docs/modes.md) of a RenderingStyle.
            styles = {'VolumeRendering', 'MaximumIntensityProjection', ...
                      'MinimumIntensityProjection', 'AverageIntensity', ...
                      'AttenuatedMaximumIntensityProjection', 'Isosurface'};
            names = {'composite', 'mip', 'minip', 'average', 'attenuated_mip', 'isosurface'};
            k = [];
            if ischar(style) || (isstring(style) && isscalar(style))
                k = find(strcmp(char(style), styles), 1);
            end
            if isempty(k)
                error('volren:invalidArgument', 'RenderingStyle must be one of %s', ...
                      strjoin(strcat('''', styles, ''''), ', '));
            end
            name = names{k};
        end
    end

    methods (Static)
        function normalized = normalizeSequence(sequence)
            % normalizeSequence  Scale an image sequence (H x W x 3 x N) to [0, 1] as a whole.
            %   With m = min and M = max over all frames and channels: m >= 0 gives
            %   sequence / M, m < 0 gives (sequence - m) / (M - m); M == m gives zeros
            %   (SPEC §9). Frames keep their relative brightness, so a fade stays a fade.
            if ~(isnumeric(sequence) || islogical(sequence)) || ~isreal(sequence) ...
                    || isempty(sequence)
                error('volren:invalidArgument', ...
                      'normalizeSequence: input must be a non-empty real image sequence');
            end
            if ndims(sequence) > 4
                error('volren:invalidArgument', ...
                      'normalizeSequence: input must be H x W x C x N, got %d dimensions', ...
                      ndims(sequence));
            end
            normalized = VolumeRender.normalizeRange(sequence, [], []);
        end

        function img = normalizeImage(img, minValue, maxValue)
            % normalizeImage  Scale an image to [0, 1] (SPEC §9).
            %   With m = min and M = max over all channels: m >= 0 gives img / M,
            %   m < 0 gives (img - m) / (M - m); M == m gives zeros, never NaN.
            %   normalizeImage(img, m, M) uses the given m and M instead (as
            %   normalizeSequence does for every frame).
            if ~(isnumeric(img) || islogical(img)) || ~isreal(img) || isempty(img)
                error('volren:invalidArgument', ...
                      'normalizeImage: input must be a non-empty real image');
            end
            if ndims(img) > 3
                error('volren:invalidArgument', ...
                      ['normalizeImage: input has %d dimensions; ', ...
                       'use normalizeSequence for sequences'], ...
                      ndims(img));
            end
            if nargin < 2
                minValue = [];
            end
            if nargin < 3
                maxValue = [];
            end
            img = VolumeRender.normalizeRange(img, minValue, maxValue);
        end

        function varargout = renderSceneFile(file, varargin)
            % renderSceneFile  Render a JSON scene file (SPEC §14) with its animation and variants.
            %   [frames, alpha, info] = VolumeRender.renderSceneFile(file) renders every
            %   frame of the scene (one for a scene without "animation"): frames is
            %   H x W x 3 x N single, finished per the scene's "output" (normalized as a
            %   sequence by default for a movie, sqrt, complement), alpha H x W x N.
            %   info = VolumeRender.renderSceneFile(file, 'Output', 'movie.mp4') writes a
            %   movie (.mp4 or a PNG pattern such as 'frames_%04d.png') or an image (.png,
            %   .npy) instead, as the command line's volren render does.
            %   Options ('Name', value):
            %     'Variant' - one of the scene's "variants" ('none' for none); default: the
            %                 scene's 'cuda' variant when rendering on CUDA, else none
            %     'Backend' - 'auto' | 'cuda' | 'cpu'; default: the scene's "backend"
            %     'Frames'  - [first last], 1-based and inclusive (frames 1 .. N)
            %     'Frame'   - the frame of an image output (1-based) [1]
            %     'Output'  - a file to write instead of returning the frames
            %   info: frames delivered, first and last (1-based), the sequence strategy and
            %   range, seconds, files written, the variant applied.
            %   The command line, this method and C++ programs render scene files through
            %   the same library calls, so the frames are the same.
            if nargin < 1 || ~ischar(file)
                error('volren:invalidArgument', 'renderSceneFile: file must be a file name');
            end
            if mod(numel(varargin), 2) ~= 0
                error('volren:invalidArgument', ...
                      'renderSceneFile: options come as ''Name'', value pairs');
            end
            opts = struct();
            for k = 1:2:numel(varargin)
                name = varargin{k};
                value = varargin{k + 1};
                if ~ischar(name)
                    error('volren:invalidArgument', 'renderSceneFile: option names are text');
                end
                switch lower(name)
                    case 'variant'
                        opts.variant = char(value);
                    case 'backend'
                        opts.backend = char(value);
                    case 'output'
                        opts.output = char(value);
                    case 'frames'
                        if ~isnumeric(value) || numel(value) ~= 2 || any(value ~= round(value))
                            error('volren:invalidArgument', ...
                                  'renderSceneFile: Frames must be [first last] (1-based)');
                        end
                        opts.frames = double([value(1) - 1, value(2)]);
                    case 'frame'
                        if ~isnumeric(value) || ~isscalar(value) || value ~= round(value)
                            error('volren:invalidArgument', ...
                                  'renderSceneFile: Frame must be one integer (1-based)');
                        end
                        opts.frame = double(value) - 1;
                    otherwise
                        error('volren:invalidArgument', ...
                              'renderSceneFile: unknown option ''%s''', name);
                end
            end
            if isfield(opts, 'output')
                varargout{1} = VolumeRender.oneBasedInfo( ...
                    volren_mex('renderSceneFile', file, opts));
                return;
            end
            [frames, alpha, info] = volren_mex('renderSceneFile', file, opts);
            varargout = {frames, alpha, VolumeRender.oneBasedInfo(info)};
            varargout = varargout(1:max(1, nargout));
        end
    end

    methods (Static, Hidden = true)
        function out = normalizeRange(x, m, M)
            % The SPEC §9 rule itself is the library's (volren::apply_range), through the MEX.
            if ~isfloat(x)
                x = double(x);
            end
            for v = {m, M}
                if ~isempty(v{1}) && (~isnumeric(v{1}) || ~isscalar(v{1}) ...
                                      || ~isreal(v{1}) || ~isfinite(v{1}))
                    error('volren:invalidArgument', ...
                          'normalize: minValue and maxValue must be finite scalars');
                end
            end
            out = volren_mex('normalize', x, double(m), double(M));
        end

        function info = oneBasedInfo(info)
            % The MEX counts frames from 0, last excluded; MATLAB users from 1, inclusive.
            info.first = info.first + 1;
        end

        function R = rotationFromAngles(angles)
            a = angles(1);
            b = angles(2);
            c = angles(3);
            Rx = [1, 0, 0; 0, cosd(a), -sind(a); 0, sind(a), cosd(a)];
            Ry = [cosd(b), 0, sind(b); 0, 1, 0; -sind(b), 0, cosd(b)];
            Rz = [cosd(c), -sind(c), 0; sind(c), cosd(c), 0; 0, 0, 1];
            R = Rx * Ry * Rz;
        end

        function v = realScalar(v, name)
            if ~(isnumeric(v) || islogical(v)) || ~isscalar(v) || ~isreal(v) || ~isfinite(v)
                error('volren:invalidArgument', '%s must be a finite real scalar, got %s', ...
                      name, VolumeRender.describe(v));
            end
            v = double(v);
        end

        function v = clipRows(v, columns, name)
            if isnumeric(v) && isempty(v)
                v = zeros(0, columns);
                return;
            end
            if ~isnumeric(v) || ~isreal(v) || ndims(v) ~= 2 || size(v, 2) ~= columns ...
                    || any(~isfinite(v(:)))
                error('volren:invalidArgument', '%s must be a finite real N x %d matrix, got %s', ...
                      name, columns, VolumeRender.describe(v));
            end
            v = double(v);
        end

        function v = realVector3(v, name)
            if ~isnumeric(v) || ~isreal(v) || numel(v) ~= 3 || ~isvector(v) || any(~isfinite(v(:)))
                error('volren:invalidArgument', '%s must be a finite real 1x3 vector, got %s', ...
                      name, VolumeRender.describe(v));
            end
            v = double(v(:)');
        end

        function v = volumeOrNone(v, name, noneAllowed)
            if isa(v, 'Volume')
                return;
            end
            if noneAllowed && ((islogical(v) && isscalar(v) && ~v) || (isnumeric(v) && isempty(v)))
                v = false;
                return;
            end
            if noneAllowed
                error('volren:invalidArgument', ...
                      '%s must be a Volume (or false for none), got %s', ...
                      name, VolumeRender.describe(v));
            end
            error('volren:invalidArgument', ...
                  '%s must be a Volume, got %s', name, VolumeRender.describe(v));
        end

        function s = describe(v)
            if ischar(v) && size(v, 1) <= 1
                s = ['''', v, ''''];
            elseif isnumeric(v) && ~isreal(v)
                s = sprintf('a complex %s', mat2str(size(v)));
            elseif isnumeric(v) || islogical(v)
                if numel(v) <= 4 && isreal(v)
                    s = mat2str(double(v));
                else
                    s = sprintf('a %s %s', mat2str(size(v)), class(v));
                end
            else
                s = sprintf('a %s', class(v));
            end
        end

        function s = bytesText(b)
            units = {'B', 'KiB', 'MiB', 'GiB', 'TiB'};
            k = 1;
            while b >= 1024 && k < numel(units)
                b = b / 1024;
                k = k + 1;
            end
            if k == 1
                s = sprintf('%d %s', b, units{k});
            else
                s = sprintf('%.1f %s', b, units{k});
            end
        end
    end
end
