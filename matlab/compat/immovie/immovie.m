function mov = immovie(X, map)
    % immovie  Make a movie (struct array of frames) from an image sequence.
    %
    %   mov = immovie(RGB) with RGB an H x W x 3 x F array returns a 1 x F struct
    %   array with fields cdata (H x W x 3, the frame) and colormap ([]), as MATLAB's
    %   immovie does. mov = immovie(X, map) with X H x W x 1 x F indexed images
    %   converts them to RGB through the colormap MAP. Play it with implay, or
    %   write it with VideoWriter's writeVideo.
    %
    %   See also implay, VideoWriter.
    if nargin < 1 || ~(isnumeric(X) || islogical(X)) || ~isreal(X) || isempty(X) || ndims(X) > 4
        error('volren:invalidArgument', 'immovie: expected an H x W x 3 x F image sequence');
    end
    frames = size(X, 4);
    if nargin >= 2
        if size(X, 3) ~= 1 || ~isnumeric(map) || size(map, 2) ~= 3
            error('volren:invalidArgument', ...
                  'immovie: indexed images need H x W x 1 x F and an N x 3 map');
        end
    elseif size(X, 3) ~= 3
        error('volren:invalidArgument', 'immovie: RGB images must be H x W x 3 x F');
    end
    mov = struct('cdata', cell(1, frames), 'colormap', cell(1, frames));
    for k = 1:frames
        if nargin >= 2
            idx = double(X(:, :, 1, k));
            if isfloat(X(1))
                idx = round(idx);          % 1-based indices
            else
                idx = idx + 1;             % integer images are 0-based
            end
            idx = min(max(idx, 1), size(map, 1));
            rgb = reshape(map(idx(:), :), [size(idx), 3]);
            mov(k).cdata = rgb;
        else
            mov(k).cdata = X(:, :, :, k);
        end
        mov(k).colormap = [];
    end
end
