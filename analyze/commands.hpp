// gs-analyze subcommands: each takes its own argv (argv[0] is the subcommand name).
#pragma once

namespace gs::analyze {

int info(int argc, char** argv);
int pack(int argc, char** argv);
int cat(int argc, char** argv);
int export_frames(int argc, char** argv);

}  // namespace gs::analyze
