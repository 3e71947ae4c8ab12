function file = write_scene_of(r, folder, rotations, xOffset)
    % write_scene_of  Write VolumeRender R's scene as a SPEC §14 scene file in FOLDER.
    %
    %   file = write_scene_of(r, folder, rotations) writes scene.json and one raw file per
    %   distinct Volume, with the camera rotation given as ROTATIONS (k x 3 angles, applied
    %   as rotate(a, b, c) in order -- scene files take angles, not matrices). The toolbox's
    %   conventions are applied here independently of VolumeRender.m: ElementSizeUm and
    %   light positions are [z y x] and become (x, y, z). xOffset (default 0) is the
    %   camera's eye offset (camera.x_offset). The C++ side (CLI or volren_mex renderScene)
    %   then renders the same scene for comparison.
    if nargin < 4
        xOffset = 0;
    end
    names = containers.Map('KeyType', 'char', 'ValueType', 'char');
    volumes = struct();
    pass = struct();
    [pass.emission, volumes] = volume_name(r.VolumeEmission, names, volumes, folder);
    [pass.absorption, volumes] = volume_name(r.VolumeAbsorption, names, volumes, folder);
    [pass.reflection, volumes] = volume_name(r.VolumeReflection, names, volumes, folder);
    if isa(r.VolumeIllumination, 'Volume')
        [pass.illumination, volumes] = volume_name(r.VolumeIllumination, names, volumes, folder);
    end
    pass.factors = struct('emission', r.FactorEmission, 'absorption', r.FactorAbsorption, ...
                          'reflection', r.FactorReflection);
    pass.color = r.Color;
    pass.opacity_threshold = r.OpacityThreshold;
    pass.element_size = fliplr(r.ElementSizeUm);
    if isa(r.VolumeGradientX, 'Volume')
        [gx, volumes] = volume_name(r.VolumeGradientX, names, volumes, folder);
        [gy, volumes] = volume_name(r.VolumeGradientY, names, volumes, folder);
        [gz, volumes] = volume_name(r.VolumeGradientZ, names, volumes, folder);
        pass.gradient = struct('x', gx, 'y', gy, 'z', gz);
    else
        pass.gradient = 'on_the_fly';
    end
    if isa(r.VolumeMask, 'Volume')
        [m, volumes] = volume_name(r.VolumeMask, names, volumes, folder);
        pass.mask = struct('mask', struct('threshold', struct('volume', m, ...
                                                             'above', r.MaskThreshold)), ...
                           'factors', struct('emission', r.MaskFactorEmission, ...
                                             'absorption', r.MaskFactorAbsorption, ...
                                             'reflection', r.MaskFactorReflection));
    end

    lights = {};
    L = r.LightSources;
    for k = 1:numel(L)
        p = L(k).Position;
        lights{end + 1} = struct('position', [p(3), p(2), p(1)], 'color', L(k).Color); %#ok<AGROW>
    end
    rotate = {};
    for k = 1:size(rotations, 1)
        rotate{end + 1} = rotations(k, :); %#ok<AGROW>
    end

    scene = struct();
    scene.image = struct('width', r.ImageResolution(1), 'height', r.ImageResolution(2));
    scene.backend = 'cpu';
    scene.camera = struct('focal_length', r.FocalLength, 'distance', r.DistanceToObject, ...
                          'x_offset', xOffset, 'rotate', {rotate});
    scene.lights = lights;
    scene.volumes = volumes;
    scene.passes = {pass};
    file = fullfile(folder, 'scene.json');
    f = fopen(file, 'w');
    fprintf(f, '%s\n', jsonencode(scene));
    fclose(f);
end

function [name, volumes] = volume_name(v, names, volumes, folder)
    % One scene volume per distinct Volume (names is a handle: containers.Map).
    key = sprintf('%d', v.Id);
    if isKey(names, key)
        name = names(key);
        return;
    end
    name = sprintf('v%d', names.Count + 1);
    names(key) = name;
    d = v.Data;
    if numel(d) == 1 && isa(d, 'single')
        volumes.(name) = struct('constant', double(d));
    else
        raw = [name, '.raw'];
        write_raw_volume(fullfile(folder, raw), d);
        types = struct('single', 'float32', 'uint8', 'uint8', 'uint16', 'uint16');
        volumes.(name) = struct('raw', raw, 'dims', [size(d, 1), size(d, 2), size(d, 3)], ...
                                'type', types.(class(d)));
    end
end
