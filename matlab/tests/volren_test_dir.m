function d = volren_test_dir()
    % volren_test_dir  A new empty temporary folder for one test (removed by the OS later).
    d = tempname();
    [ok, msg] = mkdir(d);
    if ~ok
        error('volren:io', 'volren_test_dir: cannot create %s: %s', d, msg);
    end
end
