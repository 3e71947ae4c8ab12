% This example renders a stereo image of the main channel: a red-cyan anaglyph (view it with
% red-cyan glasses) and the same pair side by side.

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

%% anaglyph: red from the left eye, green and blue from the right
render.StereoOutput = StereoRenderMode.RedCyan;
render.CameraXOffset = 0.06;
anaglyph = render.render();
imwrite(double(VolumeRender.normalizeImage(anaglyph)), fullfile(outputpath, 'stereo_anaglyph.png'));

%% the same pair side by side (left | right, twice as wide)
render.StereoOutput = StereoRenderMode.LeftRightHorizontal;
pair = render.render();
imwrite(double(VolumeRender.normalizeImage(pair)), fullfile(outputpath, 'stereo_side_by_side.png'));

switch render.StereoOutput
    case StereoRenderMode.LeftRightHorizontal
        fprintf('side by side image: %d x %d\n', size(pair, 2), size(pair, 1));
    case StereoRenderMode.RedCyan
        fprintf('anaglyph: %d x %d\n', size(anaglyph, 2), size(anaglyph, 1));
end
