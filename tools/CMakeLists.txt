foreach(tool heart-volumes heart-observe heart-phantom heart-mesh heart-activate heart-fibres
             heart-simulate heart-unload heart-ut heart-sweep heart-fit heart-report)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE heart)
endforeach()
