#version 120
#ifdef GL_ARB_shading_language_420pack
#extension GL_ARB_shading_language_420pack : require
#endif

uniform vec4 Globals[10];
uniform sampler2D smp0;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = (texture2D(smp0, v_TEXCOORD0) * Globals[8]) * Globals[9].x;
}

