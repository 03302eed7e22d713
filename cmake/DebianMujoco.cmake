# Debian's MuJoCo 2.2.2 package names /usr/include/libqhull_r/ as an include path of
# mujoco::mujoco, which exists only with libqhull-dev. Its headers do not need it: drop
# the paths that do not exist rather than install a package nothing uses. Included by the
# top CMakeLists.txt and by fuzz/CMakeLists.txt, after find_package(mujoco).
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing_includes)
foreach(_dir IN LISTS _mujoco_includes)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_existing_includes "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing_includes}")
