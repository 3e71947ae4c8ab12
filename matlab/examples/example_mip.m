% This example renders the main channel with the rendering styles other than volume
% rendering: a maximum intensity projection, an attenuated MIP, an average intensity
% projection and an isosurface lit by one light (docs/modes.md).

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
render.ElementSizeUm = elementSizeUm;
render.FocalLength = 3.0;
render.DistanceToObject = 6;
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);
render.ImageResolution = size(emission_main.Data, [1 2]);

%% maximum intensity projection: the brightest sample along each ray
render.RenderingStyle = 'MaximumIntensityProjection';
mip = render.render();
imwrite(double(VolumeRender.normalizeImage(mip)), fullfile(outputpath, 'mip.png'));

%% attenuated MIP: samples behind bright tissue fade, so the near side dominates
render.RenderingStyle = 'AttenuatedMaximumIntensityProjection';
render.Attenuation = 0.5;
attenuated = render.render();
imwrite(double(VolumeRender.normalizeImage(attenuated)), ...
        fullfile(outputpath, 'mip_attenuated.png'));

%% average intensity projection
render.RenderingStyle = 'AverageIntensity';
average = render.render();
imwrite(double(VolumeRender.normalizeImage(average)), fullfile(outputpath, 'mip_average.png'));

%% isosurface of the bright shell, lit by one light
render.RenderingStyle = 'Isosurface';
render.IsosurfaceValue = 0.3;
render.VolumeIllumination = Volume(HenyeyGreenstein(32, 0.3));
render.LightSources = LightSource([-5.672, 4.24, -2.419], [8, 8, 8]);
render.Color = [1, 0.85, 0.7];
surface = render.render();
imwrite(double(VolumeRender.normalizeImage(surface)), fullfile(outputpath, 'isosurface.png'));

fprintf('MIP maximum %.3f, average maximum %.3f\n', max(mip(:)), max(average(:)));
