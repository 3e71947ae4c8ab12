classdef VideoWriter < handle
    % VideoWriter  Write movies (the toolbox's replacement where VideoWriter is missing).
    %
    %   v = VideoWriter(filename, 'MPEG-4') writes an H.264 MP4 through the
    %   project's movie writer (libavcodec), as MATLAB's VideoWriter does:
    %     v = VideoWriter('zebrafish', 'MPEG-4');   % writes zebrafish.mp4
    %     v.FrameRate = 15;
    %     v.Quality = 100;
    %     open(v);
    %     writeVideo(v, frames);   % H x W x 3 x F in [0, 1], uint8, or a movie struct
    %     close(v);
    %   v = VideoWriter(pattern, 'PNG') (an extension) writes numbered PNGs; the
    %   pattern holds one integer conversion, e.g. 'frames/frame_%04d.png'.
    %
    %   Profiles: 'MPEG-4' (the default here, since no AVI writer exists in this
    %   toolbox) and 'PNG'. The AVI and Motion JPEG 2000 profiles are errors
    %   (volren:unsupported). Quality (0..100, default 75) sets H.264's constant
    %   rate factor: crf = round(18 + 0.33*(100 - Quality)), so Quality 100 is
    %   visually lossless (crf 18). Frames are RGB; single/double values are
    %   clamped to [0, 1]. Odd sizes are padded to even for H.264. The MP4 appears
    %   under its name only when close succeeds.
    %
    %   See also immovie, implay.

    properties
        % FrameRate  Frames per second (set before open).
        FrameRate = 30;
        % Quality  0..100 (set before open).
        Quality = 75;
    end

    properties (SetAccess = private)
        % Filename  File name with extension.
        Filename = '';
        % Path  Folder of the file.
        Path = '';
        % FileFormat  'mp4' or 'png'.
        FileFormat = 'mp4';
        % FrameCount  Frames written so far.
        FrameCount = 0;
        % Height, Width  Frame size (set by the first frame).
        Height = [];
        Width = [];
        % ColorChannels  3 (RGB).
        ColorChannels = 3;
        % VideoFormat  'RGB24'.
        VideoFormat = 'RGB24';
        % IsOpen  true between open and close.
        IsOpen = false;
    end

    properties (Dependent = true)
        % Duration  FrameCount / FrameRate in seconds.
        Duration
    end

    properties (Access = private)
        Handle = uint64(0);
        Closed = false;
    end

    methods
        function this = VideoWriter(filename, profile)
            % VideoWriter  Create a writer for FILENAME with PROFILE ('MPEG-4' or 'PNG').
            if nargin < 1 || ~ischar(filename) || isempty(filename)
                error('volren:invalidArgument', 'VideoWriter: filename must be non-empty text');
            end
            if nargin < 2
                profile = 'MPEG-4';
            end
            if ~ischar(profile)
                error('volren:invalidArgument', 'VideoWriter: profile must be text');
            end
            [folder, name, ext] = fileparts(filename);
            switch lower(profile)
                case 'mpeg-4'
                    if ~any(strcmpi(ext, {'.mp4', '.m4v'}))
                        name = [name, ext];
                        ext = '.mp4';
                    end
                    this.FileFormat = 'mp4';
                case 'png'
                    if ~strcmpi(ext, '.png')
                        name = [name, ext];
                        ext = '.png';
                    end
                    if isempty(regexp(name, '%0?\d*d', 'once'))
                        name = [name, '_%04d'];
                    end
                    this.FileFormat = 'png';
                case {'motion jpeg avi', 'uncompressed avi', 'grayscale avi', 'indexed avi', ...
                      'archival', 'motion jpeg 2000'}
                    error('volren:unsupported', ...
                          ['VideoWriter: profile ''%s'' is not available in this toolbox; ', ...
                           'use ''MPEG-4'''], ...
                          profile);
                otherwise
                    error('volren:invalidArgument', 'VideoWriter: unknown profile ''%s''', profile);
            end
            if isempty(folder)
                folder = pwd();
            end
            this.Path = folder;
            this.Filename = [name, ext];
        end

        function delete(this)
            % delete  Finish the file (as MATLAB does when a VideoWriter is cleared).
            if this.Handle ~= 0 && ~this.Closed
                try
                    this.close();
                catch
                    % Nothing useful to do in a destructor.
                end
            end
        end

        function set.FrameRate(this, v)
            if this.IsOpen %#ok<MCSUP>
                error('volren:invalidArgument', 'VideoWriter: set FrameRate before open');
            end
            if ~isnumeric(v) || ~isscalar(v) || ~isreal(v) || ~(v > 0) || ~isfinite(v)
                error('volren:invalidArgument', 'VideoWriter: FrameRate must be a positive number');
            end
            this.FrameRate = double(v);
        end

        function set.Quality(this, v)
            if this.IsOpen %#ok<MCSUP>
                error('volren:invalidArgument', 'VideoWriter: set Quality before open');
            end
            if ~isnumeric(v) || ~isscalar(v) || ~isreal(v) || v < 0 || v > 100
                error('volren:invalidArgument', 'VideoWriter: Quality must be in [0, 100]');
            end
            this.Quality = double(v);
        end

        function d = get.Duration(this)
            d = this.FrameCount / this.FrameRate;
        end

        function open(this)
            % open  Open the file for writing (the frame size comes with the first frame).
            if this.Closed
                error('volren:invalidArgument', 'VideoWriter: cannot reopen a closed writer');
            end
            if ~exist(this.Path, 'dir')
                error('volren:io', 'VideoWriter: folder %s does not exist', this.Path);
            end
            this.IsOpen = true;
        end

        function writeVideo(this, frames)
            % writeVideo  Append frames: H x W x 3 [x F] (single/double in [0, 1] or
            %   uint8), H x W [x 1 x F] grey, or a struct array with field cdata.
            if ~this.IsOpen
                error('volren:invalidArgument', 'VideoWriter: call open(v) before writeVideo');
            end
            if isstruct(frames)
                if ~isfield(frames, 'cdata')
                    error('volren:invalidArgument', ...
                          'VideoWriter: a movie struct needs the field cdata');
                end
                for k = 1:numel(frames)
                    this.writeVideo(frames(k).cdata);
                end
                return;
            end
            if ~(isnumeric(frames) || islogical(frames)) || ~isreal(frames) || isempty(frames) ...
                    || ndims(frames) > 4 || ~any(size(frames, 3) == [1 3])
                error('volren:invalidArgument', ...
                      'VideoWriter: frames must be H x W x 3 x F (or H x W x 1 x F) real arrays');
            end
            h = size(frames, 1);
            w = size(frames, 2);
            if this.Handle == 0
                target = fullfile(this.Path, this.Filename);
                crf = round(18 + 0.33 * (100 - this.Quality));
                this.Handle = volren_mex('movieOpen', target, w, h, this.FrameRate, crf);
                this.Height = h;
                this.Width = w;
            elseif h ~= this.Height || w ~= this.Width
                error('volren:invalidArgument', ...
                      'VideoWriter: frame size %dx%d differs from %dx%d', ...
                      w, h, this.Width, this.Height);
            end
            this.FrameCount = volren_mex('movieAdd', this.Handle, frames);
        end

        function close(this)
            % close  Finish the file.
            if this.Closed
                return;
            end
            this.Closed = true;
            this.IsOpen = false;
            if this.Handle ~= 0
                h = this.Handle;
                this.Handle = uint64(0);
                this.FrameCount = volren_mex('movieClose', h);
            end
        end
    end
end
