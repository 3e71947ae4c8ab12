% This example renders the main channel with each shading model (docs/shading.md): the
% original toolbox's illumination table, Lambert and Blinn-Phong with a headlight, and no
% reflected light at all.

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
render.Color = [1, 0.85, 0.7];
render.FactorEmission = 0.5;
render.VolumeIllumination = Volume(HenyeyGreenstein(64, 0.8));
render.LightSources = LightSource([-5.672, 4.24, -2.419], [0.6, 0.6, 0.6]);

%% the illumination table (the original toolbox's model)
render.Shading = 'table';
table = render.render();
imwrite(double(VolumeRender.normalizeImage(table)), fullfile(outputpath, 'shading_table.png'));

%% Lambert, with a headlight added to the light
render.Shading = 'lambert';
render.Headlight = [0.5, 0.5, 0.5];
lambert = render.render();
imwrite(double(VolumeRender.normalizeImage(lambert)), fullfile(outputpath, 'shading_lambert.png'));

%% Blinn-Phong: ambient, diffuse and white specular highlights
render.Shading = 'blinn_phong';
render.Ambient = 0.1;
render.Diffuse = 0.7;
render.Specular = 0.4;
render.SpecularExponent = 24;
phong = render.render();
imwrite(double(VolumeRender.normalizeImage(phong)), fullfile(outputpath, 'shading_blinn_phong.png'));

%% no reflected light: emission and absorption only
render.Shading = 'none';
none = render.render();
imwrite(double(VolumeRender.normalizeImage(none)), fullfile(outputpath, 'shading_none.png'));

fprintf('maximum: table %.3f, lambert %.3f, blinn_phong %.3f, none %.3f\n', ...
        max(table(:)), max(lambert(:)), max(phong(:)), max(none(:)));
