% This example cuts the main channel open: a clip plane removes the part x > 0.2 of the
% elongated body, so it ends in a cut face; then a clip box keeps a slab through its middle. Clipping narrows each ray before it is
% marched (docs/clipping.md), so no data is changed or uploaded again.

%% init
% estimate working path, so that the script runs from any location
workingpath = fileparts(mfilename('fullpath'));

% add the toolbox to the path (unless it is there already)
if ~exist('VolumeRender', 'class') && ~exist('VolumeRender', 'file')
    addpath(fullfile(workingpath, '..'));
end

% the volume file -- change this to your data
filename = fullfile(workingpath, 'h5-data', 'phantom.h5');
outputpath = fullfile(workingpath, 'output');
if ~isempty(getenv('VOLREN_EXAMPLE_DATA')), filename = getenv('VOLREN_EXAMPLE_DATA'); end
if ~isempty(getenv('VOLREN_EXAMPLE_OUT')), outputpath = getenv('VOLREN_EXAMPLE_OUT'); end
if ~exist(outputpath, 'dir'), mkdir(outputpath); end

dataset = '/anatomy/average_brain';
data_main = h5read(filename, dataset);
elementSizeUm = h5readatt(filename, dataset, 'element_size_um');
emission_main = Volume(data_main);

%% setup renderer
render = VolumeRender();
render.VolumeEmission = emission_main;
render.VolumeAbsorption = emission_main;
render.VolumeIllumination = Volume(HenyeyGreenstein(64));
render.LightSources = LightSource([-15, 15, 0], [1, 1, 1]);
render.ElementSizeUm = elementSizeUm;
render.FocalLength = 3.0;
render.DistanceToObject = 6;
render.FactorAbsorption = 4;
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);
render.ImageResolution = size(emission_main.Data, [1 2]);

%% a clip plane: keep x <= 0.2, the side its normal [-1 0 0] points to (world x, y, z;
% dot(n, x) >= -0.2)
render.ClipPlanes = [-1, 0, 0, -0.2];
half = render.render();
imwrite(double(VolumeRender.normalizeImage(half)), fullfile(outputpath, 'clip_plane.png'));

%% a clip box as well: only the part inside both is rendered
render.ClipBoxes = [0, 0, 0, 0.6, 2, 2];   % centre, edge lengths: a slab |x| <= 0.3
slab = render.render();
imwrite(double(VolumeRender.normalizeImage(slab)), fullfile(outputpath, 'clip_box.png'));
fprintf('clipped images: %d x %d\n', size(slab, 2), size(slab, 1));
