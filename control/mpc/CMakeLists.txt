# QihMpc is a template on the horizon (qih_mpc.hpp); its size-free part, the terminal
# ingredients (DARE, Lyapunov, level), is compiled once here.
target_sources(usv_control PRIVATE terminal_ingredients.cpp)
