% This example uses two channels and two light sources to render one static image
% (the original toolbox's example1, on the phantom of SPEC §13).

%% init
% estimate working path, so that the script runs from any location
workingpath = fileparts(mfilename('fullpath'));

% add the toolbox to the path (unless it is there already)
if ~exist('VolumeRender', 'class') && ~exist('VolumeRender', 'file')
    addpath(fullfile(workingpath, '..'));
end

% the volume file -- change this to your data, e.g. ViBE-Z_72hpf_v1.h5; make the phantom with
%   volren phantom phantom.h5 --size 800 500 500
filename = fullfile(workingpath, 'h5-data', 'phantom.h5');
% where the images go
outputpath = fullfile(workingpath, 'output');
% (the tests run the examples on a small phantom through these two variables)
if ~isempty(getenv('VOLREN_EXAMPLE_DATA')), filename = getenv('VOLREN_EXAMPLE_DATA'); end
if ~isempty(getenv('VOLREN_EXAMPLE_OUT')), outputpath = getenv('VOLREN_EXAMPLE_OUT'); end
if ~exist(outputpath, 'dir'), mkdir(outputpath); end

dataset = '/anatomy/average_brain';
data_main = h5read(filename, dataset);
elementSizeUm = h5readatt(filename, dataset, 'element_size_um');
emission_main = Volume(data_main);

dataset = '/expression/3A10';
data_structure = h5read(filename, dataset);
emission_structure = Volume(data_structure);

%% setup general render settings
% create render object
render = VolumeRender();

% setup illumination settings: a Henyey-Greenstein table and two lights ([z y x], colour)
render.VolumeIllumination = Volume(HenyeyGreenstein(64));
render.LightSources = [LightSource([500, 1000, 550], [0, 1, 1]), ...
                       LightSource([0, 550, 90], [1, 0.5, 1])];

% misc parameters
render.ElementSizeUm = elementSizeUm;
render.FocalLength = 3.0;
render.DistanceToObject = 6;

render.rotate(125, 25, 0);

render.OpacityThreshold = 0.9;

% setup image size (of the resulting 2D image)
render.ImageResolution = size(emission_structure.Data, [1, 2]);

%% first image (structure)

% set render volumes
render.VolumeEmission = emission_structure;
render.VolumeAbsorption = emission_structure;
render.FactorEmission = 2;
render.FactorAbsorption = 0.6;
render.FactorReflection = 0.4;

render.Color = [1, 1, 0];

rendered_image_structure = render.render();

render.memInfo();

%% second image (main channel)
absorptionVolume = Volume(data_main);
absorptionVolume.resize(0.5);
absorptionVolume.normalize(0, 1);

render.VolumeEmission = emission_main;
render.VolumeAbsorption = absorptionVolume;
% make it kind of transparent
render.FactorEmission = 1;
render.FactorAbsorption = 0.4;
render.FactorReflection = 0.6;
render.Color = [1, 1, 1];

rendered_image_main = render.render();

%% save the combined image
combined = VolumeRender.normalizeImage(rendered_image_main + rendered_image_structure);
imwrite(double(combined), fullfile(outputpath, 'example1.png'));
