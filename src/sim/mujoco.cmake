# find_package(mujoco) with a fix for Debian's libmujoco-dev 2.2.2, whose exported target lists
# /usr/include/libqhull_r/ in its include directories even when libqhull-dev is not installed
# (CMake then refuses to generate). Only existing include directories are kept; MuJoCo's public
# headers do not need qhull.
find_package(mujoco REQUIRED)
get_target_property(_seqsync_mujoco_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
if(_seqsync_mujoco_inc)
  set(_seqsync_mujoco_kept "")
  foreach(_dir IN LISTS _seqsync_mujoco_inc)
    if(EXISTS "${_dir}")
      list(APPEND _seqsync_mujoco_kept "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_seqsync_mujoco_kept}")
endif()
