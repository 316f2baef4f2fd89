/* system.h - the system family's own header: what a system file (built-in or written in a scene) uses
 * besides the description in chaoslab.h: the model (model.h), surfaces (surface.h), the drawing (draw.h)
 * and expressions with variables (expr.h). */
#ifndef CL_SYSTEM_H
#define CL_SYSTEM_H

#include "expr.h"
#include "system/draw.h"
#include "system/model.h"
#include "system/surface.h"

#endif /* CL_SYSTEM_H */
