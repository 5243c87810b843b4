sph_add_application(sphInfo SOURCES sphInfo/sphInfo.cpp)
