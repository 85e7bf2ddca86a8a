# The QihMpc and QpSolver sizes that sim_host/ and firmware/ run, compiled once (the headers
# declare them extern): one horizon per file, the host tools' sizes apart so usv-fw does not link them.
target_sources(usv_control PRIVATE instances_article.cpp instances_ours.cpp instances_host.cpp)
