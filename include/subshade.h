/* subshade.h - the whole public API of subshade, a C11 library for smooth
 * blended subdivision shading (Bakker, Barendrecht, Kosinka: "Smooth Blended
 * Subdivision Shading").  Every public name starts with ss_ / SS_.
 *
 * Layers, one header each (read them in this order):
 *   subshade/core.h     results, errors, warnings, limits
 *   subshade/mesh.h     polygon meshes, validation, topology
 *   subshade/io.h       OBJ / PLY / OFF reading and writing
 *   subshade/refine.h   uniform Catmull-Clark and Loop refinement, stencils
 *   subshade/limit.h    limit positions, tangents and normals
 *   subshade/shade.h    subdivided normals, blend weights A1-A4, blended normals
 *   subshade/render.h   software renderer and PNG output
 *   subshade/analysis.h eigen-analysis and smoothness measurement
 */
#ifndef SUBSHADE_H
#define SUBSHADE_H
#include "subshade/core.h"
#include "subshade/mesh.h"
#include "subshade/io.h"
#include "subshade/refine.h"
#include "subshade/limit.h"
#include "subshade/shade.h"
#include "subshade/render.h"
#include "subshade/analysis.h"
#endif
