// gs-analyze subcommands: each takes its own argv (argv[0] is the subcommand name).
#pragma once

namespace gs::analyze {

int info(int argc, char** argv);
int pack(int argc, char** argv);
int cat(int argc, char** argv);
int export_frames(int argc, char** argv);
int import_run(int argc, char** argv);
int rheology(int argc, char** argv);
int laws(int argc, char** argv);
int tessellate(int argc, char** argv);
int correlate(int argc, char** argv);
int persistence(int argc, char** argv);
int clusters(int argc, char** argv);
int profile(int argc, char** argv);
int network(int argc, char** argv);
int motion(int argc, char** argv);
int fields(int argc, char** argv);
int all(int argc, char** argv);

}  // namespace gs::analyze
