/* Subcommands of the aerial CLI: one file each (cmd_<name>.c), registered in main.c. */
#ifndef AERIAL_COMMANDS_H
#define AERIAL_COMMANDS_H

typedef int (*aerial_command_fn)(int argc, char** argv); /* argv[0] = subcommand name */

int cmd_attenuation(int argc, char** argv);
int cmd_lut(int argc, char** argv);
int cmd_visibility(int argc, char** argv);
int cmd_cameras(int argc, char** argv);
int cmd_demo(int argc, char** argv);
int cmd_capture(int argc, char** argv);
int cmd_track(int argc, char** argv);
/* estimation */
int cmd_estimate(int argc, char** argv);
int cmd_estimate_samples(int argc, char** argv);
int cmd_sun(int argc, char** argv);
int cmd_calibrate_geometry(int argc, char** argv);
int cmd_sky_mask(int argc, char** argv);
/* exposure brackets (the tools library) */
int cmd_calibrate_response(int argc, char** argv);
int cmd_merge_hdr(int argc, char** argv);
int cmd_sky(int argc, char** argv);
/* CPU rendering */
int cmd_apply(int argc, char** argv);
int cmd_remove(int argc, char** argv);
int cmd_transfer(int argc, char** argv);

#endif
