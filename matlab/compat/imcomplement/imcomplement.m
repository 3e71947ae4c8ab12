function out = imcomplement(img)
    % imcomplement  Complement of an image: dark becomes light and light dark.
    %
    %   out = imcomplement(img) for a floating-point image (single, double) is
    %   1 - img, its class kept; for an unsigned integer image (uint8, uint16,
    %   ...) intmax - img; for a signed integer image -1 - img (so that the
    %   class's smallest value becomes its largest); for a logical image ~img.
    %   The image may have any size (greyscale, RGB, a sequence). This is the
    %   documented behaviour of the Image Processing Toolbox's imcomplement,
    %   which the original toolbox's examples use for white backgrounds
    %   (SPEC §9); volren_setup adds it only where no imcomplement exists.
    %
    %   See also VolumeRender.normalizeSequence.
    if nargin ~= 1 || ~(isnumeric(img) || islogical(img)) || ~isreal(img)
        error('volren:invalidArgument', ...
              'imcomplement: img must be a real numeric or logical array');
    end
    if islogical(img)
        out = ~img;
    elseif isfloat(img)
        out = 1 - img;
    elseif intmin(class(img)) == 0
        out = intmax(class(img)) - img;
    else
        out = -1 - img;   % exact in the class: -1 - intmin = intmax
    end
end
