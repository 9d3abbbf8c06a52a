include(EchorigTesting)
# One folder per component; each registers its tests with labels
# unit / integration / hil.
foreach(dir support core scenario control bridge sim controller run sweep hil install view spy examples)
  echorig_add_subdir(${dir})
endforeach()
