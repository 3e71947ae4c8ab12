% This example uses two channels and one light source to render the movie of the paper's case
% study (SPEC §13): 240 frames turning by 1200 degrees in total,
%   frames   1- 30  the main channel rotating,
%   frames  31-210  its interior and one half fading (emission times 1 -> 0.2 inside a mask),
%   frames 211-240  the remaining shell rotating,
% then the structure channel (green) for all 240 frames, added to the main channel; the sum is
% normalized as a sequence, square-rooted, complemented (white background) and saved.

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

dataset = '/expression/3A10';
data_structure = h5read(filename, dataset);

% create volumes
emission_structure = Volume(data_structure);
emission_main = Volume(data_main);

% the mask: the interior (the volume shrunk by a margin, thresholded) and one half (y)
mask_margin = round(min(size(data_main)) / 5);
mask_content_size = size(emission_main.Data) - 2 * mask_margin;
half_size = emission_main.size() / 2;

mask = Volume(data_main);
mask.resize(mask_content_size);
mask.pad(mask_margin, 0);
mask.Data(mask.Data > 0.1) = 1;
mask.Data(mask.Data <= 0.1) = 0;
mask.Data(1:end, half_size(2):end, 1:end) = 1;

%% setup for rendering main channel

% total frames of the movie
total_frames = 240;

% rotation performed in the entire movie
rotation_of_movie = 1200;

% create empty structure for all rendered images
rendered_images_main = zeros([size(emission_structure.Data, 2), ...
                              size(emission_structure.Data, 1), ...
                              3, ...
                              total_frames]);

% create render object
render = VolumeRender();

% setup render options
render.Color = [1, 1, 1];

render.FactorEmission = 1;
render.FactorAbsorption = 1;
render.FactorReflection = 1;

render.ElementSizeUm = elementSizeUm;
render.FocalLength = 3;
render.DistanceToObject = 6;
render.OpacityThreshold = 0.95;

% rotate
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);

% setup illumination: one white light
render.LightSources = LightSource([-15, 15, 0], [1, 1, 1]);
render.VolumeIllumination = Volume(HenyeyGreenstein(64, 0.8));

% setup volumes: emission = absorption
render.VolumeAbsorption = emission_main;
render.VolumeEmission = emission_main;

% setup image size (of the resulting 2D image)
render.ImageResolution = size(emission_main.Data, [1 2]);

% rotation per step
beta = rotation_of_movie / total_frames;

% set to true in order to get a stereo image (anaglyph)
stereo = false;

if stereo
    render.StereoOutput = StereoRenderMode.RedCyan;
    render.CameraXOffset = 0.06;
end

% false: fade by changing the emission data (as the original toolbox does: one re-upload per
% frame); true: fade with the renderer's mask factor (no data changes, no uploads)
use_mask_factor = false;

%% render main channel
start_frame = 1;
end_frame = total_frames / 8;
for i = start_frame:end_frame
    rendered_images_main(:, :, :, i) = render.render();

    % rotate object
    render.rotate(0, beta, 0);
end

% fade out the interior and one half of the volume
start_frame = (total_frames / 8) + 1;
end_frame = total_frames - (total_frames / 8);

% compute factor for dimming
n = end_frame - start_frame + 1;
factor = linspace(1, 0.2, n);

inside = logical(mask.Data);
if use_mask_factor
    render.VolumeMask = mask;
end
for i = start_frame:end_frame
    f = factor(i - start_frame + 1);
    if use_mask_factor
        render.MaskFactorEmission = f;
    else
        % one assignment per frame: edit a copy and assign it (an indexed assignment to
        % render.VolumeEmission.Data(inside) works too, but copies the whole array each time)
        d = data_main;
        d(inside) = f * data_main(inside);
        render.VolumeEmission.Data = d;
    end

    rendered_images_main(:, :, :, i) = render.render();

    % rotate object
    render.rotate(0, beta, 0);
end

render.memInfo()

start_frame = end_frame + 1;
end_frame = total_frames;
for i = start_frame:end_frame
    rendered_images_main(:, :, :, i) = render.render();

    % rotate object
    render.rotate(0, beta, 0);
end

%% setup for rendering structure image channel
% reset render
render.RotationMatrix = eye(3);
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);
render.VolumeMask = false;

% setup render
render.ImageResolution = size(emission_structure.Data, [1 2]);

render.VolumeAbsorption = emission_structure;
render.VolumeEmission = emission_structure;

render.FactorEmission = 1;
render.FactorAbsorption = 2;
render.FactorReflection = 1;

render.Color = [0, 1, 0];

%% render structure image channel, all frames in one call
rendered_images_structure = render.renderSequence(total_frames, [0, beta, 0]);

%% create one movie
rendered_images_combined = rendered_images_main + double(rendered_images_structure);

normalized_images = VolumeRender.normalizeSequence(rendered_images_combined);
% sqrt, then the complement: a white background (imcomplement is the Image Processing
% Toolbox's; in Octave the toolbox brings its own, see volren_setup)
normalized_images = imcomplement(sqrt(normalized_images));

mov = immovie(normalized_images);
implay(mov, 15);

% save to file
v = VideoWriter(fullfile(outputpath, 'zebrafish'), 'MPEG-4');
v.FrameRate = 15;
v.Quality = 100;
open(v);
writeVideo(v, normalized_images);
close(v);

%% save 360 degree image excerpt
frame_start = 15;
rel_i = round(linspace(0, 360, 8) / 5);

for i = 1:8
    filename = fullfile(outputpath, sprintf('rotation_%d.png', i));
    imwrite(normalized_images(:, :, :, frame_start + rel_i(i)), filename);
end
