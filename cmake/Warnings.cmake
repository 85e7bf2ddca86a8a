# Warning flags shared by every target of the project.
add_library(usv_warnings INTERFACE)
target_compile_options(usv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                              -Wdouble-promotion)
if(USV_WERROR)
  target_compile_options(usv_warnings INTERFACE -Werror)
endif()

# Code that runs on the vessel (control/, firmware/) is built without exceptions and RTTI.
add_library(usv_embedded_flags INTERFACE)
target_compile_options(usv_embedded_flags INTERFACE -fno-exceptions -fno-rtti)
