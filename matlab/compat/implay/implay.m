function implay(mov, fps)
    % implay  Play a movie or image sequence in a figure window.
    %
    %   implay(mov) plays the frames of a movie struct array (from immovie) or of
    %   an H x W x 3 x F array; implay(mov, fps) sets the frame rate (default 20).
    %   Without a display (octave-cli, CI) it only warns (volren:noDisplay) and
    %   returns, so scripts that end by playing their movie still run through.
    %
    %   See also immovie, VideoWriter.
    if nargin < 2
        fps = 20;
    end
    if ~isnumeric(fps) || ~isscalar(fps) || ~isreal(fps) || ~(fps > 0) || ~isfinite(fps)
        error('volren:invalidArgument', 'implay: fps must be a positive number');
    end
    if isstruct(mov) && isfield(mov, 'cdata')
        frames = numel(mov);
        frame = @(k) mov(k).cdata;
    elseif (isnumeric(mov) || islogical(mov)) && ndims(mov) <= 4
        frames = size(mov, 4);
        frame = @(k) mov(:, :, :, k);
    else
        error('volren:invalidArgument', ...
              'implay: expected a movie struct or an H x W x 3 x F array');
    end
    if ~have_display()
        warning('volren:noDisplay', 'implay: no display available; %d frames not shown', frames);
        return;
    end
    f = figure('Name', 'implay');
    for k = 1:frames
        if ~ishandle(f)
            break;
        end
        img = frame(k);
        if isfloat(img)
            img = min(max(img, 0), 1);
        end
        image(img);
        axis image off;
        title(sprintf('frame %d / %d', k, frames));
        drawnow;
        pause(1 / fps);
    end
end

function t = have_display()
    t = false;
    try
        if exist('have_window_system', 'builtin') || exist('have_window_system')
            t = have_window_system() && ~isempty(available_graphics_toolkits());
        else
            t = usejava('desktop');
        end
    catch
        t = false;
    end
end
