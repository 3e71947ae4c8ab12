% This example renders the isosurface of the main channel, lit by one light, with the
% trilinear filter and with the cubic B-spline: the cubic shading has no voxel staircase
% (docs/interpolation.md).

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

%% the isosurface of the bright shell, lit by one light
render.RenderingStyle = 'Isosurface';
render.IsosurfaceValue = 0.3;
render.VolumeIllumination = Volume(HenyeyGreenstein(32, 0.3));
render.LightSources = LightSource([-5.672, 4.24, -2.419], [8, 8, 8]);
render.Color = [1, 0.85, 0.7];

%% trilinear (the default) and the cubic B-spline
render.Interpolation = 'trilinear';
trilinear = render.render();
imwrite(double(VolumeRender.normalizeImage(trilinear)), ...
        fullfile(outputpath, 'isosurface_trilinear.png'));
render.Interpolation = 'cubic_bspline';
cubic = render.render();
imwrite(double(VolumeRender.normalizeImage(cubic)), ...
        fullfile(outputpath, 'isosurface_cubic_bspline.png'));

fprintf('largest difference %.3f\n', max(abs(cubic(:) - trilinear(:))));
