/**
 * @file asphaltdem.h
 * @brief Umbrella header of libasphaltdem: includes every public header.
 */
#ifndef ASPHALTDEM_H
#define ASPHALTDEM_H
#include <asphaltdem/base.h>
#include <asphaltdem/world.h>
#include <asphaltdem/contact.h>
#include <asphaltdem/fixture.h>
#include <asphaltdem/integrator.h>
#include <asphaltdem/material.h>
#include <asphaltdem/specimen.h>
#include <asphaltdem/experiment.h>
#include <asphaltdem/wheel_tracking.h>
#include <asphaltdem/io.h>
#endif
