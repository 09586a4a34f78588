#include "pipeline/app/cli_app.hpp"

int main(int argc, char** argv) { return semex::app::run_cli(argc, argv); }
