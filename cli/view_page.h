/* cli/view_page.h - the viewer page `subshade view` fills in, generated at
 * build time by viewer/build.sh (viewer/page.html with three.js, lil-gui and
 * viewer/viewer.js embedded).  The mesh data goes in at byte
 * ss_view_page_data_at.  When the build had no node/npm, ss_view_page_len is
 * 0 and ss_view_page_missing says why. */
#ifndef SS_CLI_VIEW_PAGE_H
#define SS_CLI_VIEW_PAGE_H
#include <stddef.h>

extern const unsigned char ss_view_page[];
extern const size_t ss_view_page_len;
extern const size_t ss_view_page_data_at;
extern const char ss_view_page_missing[];
#endif
