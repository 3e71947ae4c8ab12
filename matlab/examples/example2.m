% This example uses one channel and one light source to render a movie of 30 frames,
% turning the object by 12 degrees per frame.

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

%% setup renderer
% create render object
render = VolumeRender();

render.ElementSizeUm = elementSizeUm;

% setup illumination settings
render.VolumeIllumination = Volume(HenyeyGreenstein(64));

render.LightSources = LightSource([-15, 15, 0], [1, 1, 1]);
render.FocalLength = 3.0;
render.DistanceToObject = 6.0;
render.rotate(90, 0, 0);

% rotate some more
render.rotate(-15, -15, 15);

% create volumes
emission_main = Volume(data_main);

% setup image size (of the resulting 2D image)
render.ImageResolution = size(emission_main.Data, [1 2]);

% set render volumes
render.VolumeEmission = emission_main;
render.VolumeAbsorption = emission_main;
render.FactorReflection = 1;
render.FactorEmission = 1;
render.FactorAbsorption = 4;

render.Color = [1, 1, 1];

%% perform rendering of video sequence
nStep = 30;
rendered_image = zeros([size(emission_main.Data, 2), ...
                        size(emission_main.Data, 1), ...
                        3, nStep]);

beta = 360 / nStep;
for i = 1:nStep
    disp(['image ', num2str(i)]);

    % rotate object
    render.rotate(0, beta, 0);

    rendered_image(:, :, :, i) = render.render();
end
% (render.renderSequence(nStep, [0 beta 0]) renders all frames in one call)

normalizedImages = VolumeRender.normalizeSequence(rendered_image);

%% create video and play it
mov = immovie(normalizedImages);
implay(mov);

% save to file
v = VideoWriter(fullfile(outputpath, 'example2'), 'MPEG-4');
v.FrameRate = 15;
open(v);
writeVideo(v, normalizedImages);
close(v);

imwrite(normalizedImages(:, :, :, 1), fullfile(outputpath, 'example2_frame01.png'));
