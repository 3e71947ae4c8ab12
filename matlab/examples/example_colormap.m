% This example renders the main channel through transfer functions (docs/transfer.md): the
% magma colormap, an alphamap that leaves the faint background transparent, and data limits
% that choose the range of values the maps span.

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
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);
render.ImageResolution = size(emission_main.Data, [1 2]);

%% transfer functions
render.DataLimits = [min(data_main(:)), max(data_main(:))];
render.Colormap = 'magma';
% absorption per value t in [0, 1]: none below 0.15, rising to 40 at the top
render.Alphamap = [0 0; 0.15 0; 1 40];
image = render.render();
imwrite(double(VolumeRender.normalizeImage(image)), fullfile(outputpath, 'colormap_magma.png'));

%% a colormap as N x 3 rows: black -> orange -> white
render.Colormap = [0 0 0; 1 0.5 0; 1 1 1];
image = render.render();
imwrite(double(VolumeRender.normalizeImage(image)), fullfile(outputpath, 'colormap_rows.png'));
fprintf('colormap images: %d x %d\n', size(image, 2), size(image, 1));
