% This example renders the two channels of the phantom together: once summed (each channel
% rendered on its own and the images added, so the expression pattern shows through the
% anatomy's shell) and once composited in one ray march (PassCombine = 'composite', so each
% channel hides what lies behind it), and writes the two side by side.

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

elementSizeUm = h5readatt(filename, '/anatomy/average_brain', 'element_size_um');
anatomy = Volume(h5read(filename, '/anatomy/average_brain'));
expression = Volume(h5read(filename, '/expression/3A10'));
table = Volume(HenyeyGreenstein(64));
light = LightSource([-15, 15, 0], [1, 1, 1]);

%% the expression channel: green, strongly absorbing
inner = VolumeRender();
inner.VolumeEmission = expression;
inner.VolumeAbsorption = expression;
inner.VolumeIllumination = table;
inner.LightSources = light;
inner.ElementSizeUm = elementSizeUm;
inner.Color = [0.2, 1, 0.3];
inner.FactorAbsorption = 100;
inner.FactorReflection = 4;

%% the anatomy channel: grey; it renders both (its camera, image size, backend)
render = VolumeRender();
render.VolumeEmission = anatomy;
render.VolumeAbsorption = anatomy;
render.VolumeIllumination = table;
render.LightSources = light;
render.ElementSizeUm = elementSizeUm;
render.Color = [0.8, 0.8, 0.8];
render.FactorAbsorption = 20;
render.rotate(90, 0, 0);
render.rotate(-15, 15, 15);
render.ImageResolution = size(anatomy.Data, [1 2]);
render.Channels = inner;

%% summed, then composited
render.PassCombine = 'sum';
summed = render.render();
render.PassCombine = 'composite';
occluded = render.render();

% one scale for both, so the images compare
m = max([summed(:); occluded(:)]);
both = sqrt([summed, occluded] / m);
imwrite(double(both), fullfile(outputpath, 'occlusion_sum_vs_composite.png'));
fprintf('green light: %.4g summed, %.4g composited\n', sum(sum(summed(:, :, 2))), ...
        sum(sum(occluded(:, :, 2))));
