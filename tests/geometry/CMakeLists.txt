# The tests write their own fixtures with the libraries the readers use (zlib, teem, niftilib).
superz_add_tests(superz::geometry superz_nifti superz_teem ZLIB::ZLIB OpenMeshCore)
