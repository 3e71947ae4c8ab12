function run_example(file, data, outdir)
    % run_example  Run an example script on DATA (an HDF5 phantom) and check what it wrote.
    %
    %   run_example(file, data, outdir) runs the script FILE with VOLREN_EXAMPLE_DATA = data
    %   and VOLREN_EXAMPLE_OUT = outdir (the two variables the examples read), then checks
    %   that it wrote its images and movies: every expected file exists and is not empty,
    %   every PNG has the expected size and is not blank. Errors fail the ctest.
    if exist(outdir, 'dir')
        confirm_recursive_rmdir(false, 'local');
        rmdir(outdir, 's');
    end
    mkdir(outdir);
    setenv('VOLREN_EXAMPLE_DATA', data);
    setenv('VOLREN_EXAMPLE_OUT', outdir);
    dims = size(h5read(data, '/anatomy/average_brain'));
    image = [dims(2), dims(1)];     % rows = y, columns = x
    [~, name] = fileparts(file);
    mp4 = volren_mex('backends').mp4;
    switch name
        case 'example1'
            expected = {'example1.png', image};
        case 'example1_grad'
            expected = {'example1_grad.png', image; 'example1_grad_on_the_fly.png', image};
        case 'example2'
            expected = {'example2_frame01.png', image};
            if mp4, expected(end + 1, :) = {'example2.mp4', []}; end
        case 'example3'
            expected = cell(0, 2);
            for k = 1:8
                expected(end + 1, :) = {sprintf('rotation_%d.png', k), image}; %#ok<AGROW>
            end
            if mp4, expected(end + 1, :) = {'zebrafish.mp4', []}; end
        case 'example_clip'
            expected = {'clip_plane.png', image; 'clip_box.png', image};
        case 'example_mip'
            expected = {'mip.png', image; 'mip_attenuated.png', image; ...
                        'mip_average.png', image; 'isosurface.png', image};
        case 'example_interpolation'
            expected = {'isosurface_trilinear.png', image; 'isosurface_cubic_bspline.png', image};
        case 'example_stereo'
            expected = {'stereo_anaglyph.png', image; ...
                        'stereo_side_by_side.png', [image(1), 2 * image(2)]};
        case 'example_occlusion'
            expected = {'occlusion_sum_vs_composite.png', [image(1), 2 * image(2)]};
        case 'example_colormap'
            expected = {'colormap_magma.png', image; 'colormap_rows.png', image};
        case 'example_shading'
            expected = {'shading_table.png', image; 'shading_lambert.png', image; ...
                        'shading_blinn_phong.png', image; 'shading_none.png', image};
        otherwise
            error('volren:invalidArgument', 'run_example: no expectations for %s', name);
    end
    warning('off', 'volren:noDisplay');
    tic;
    run_script(file);
    fprintf('run_example: %s ran in %.1f s\n', name, toc);
    for k = 1:size(expected, 1)
        f = fullfile(outdir, expected{k, 1});
        info = dir(f);
        if numel(info) ~= 1 || info.bytes == 0
            error('volren:io', 'run_example: %s did not write %s', name, expected{k, 1});
        end
        if ~isempty(expected{k, 2})
            img = imread(f);
            if size(img, 1) ~= expected{k, 2}(1) || size(img, 2) ~= expected{k, 2}(2)
                error('volren:internal', 'run_example: %s is %dx%d, expected %dx%d', ...
                      expected{k, 1}, size(img, 2), size(img, 1), expected{k, 2}(2), ...
                      expected{k, 2}(1));
            end
            if max(img(:)) == min(img(:))
                error('volren:internal', 'run_example: %s is blank', expected{k, 1});
            end
        end
        fprintf('run_example: %s wrote %s (%d bytes)\n', name, expected{k, 1}, info.bytes);
    end
end

function run_script(file)
    % A function workspace of its own, as if the script ran from the command line.
    run(file);
end
