#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

attribute vec4 a_POSITION0;

void main()
{
    gl_Position = a_POSITION0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

