// A header with #pragma once: a second #include of it adds nothing.
#pragma once
uniform float once_value = 2;
