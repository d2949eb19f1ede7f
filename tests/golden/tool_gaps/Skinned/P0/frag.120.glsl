#version 120

uniform vec4 Globals[22];
varying vec3 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(clamp(v_TEXCOORD0, vec3(0.0), vec3(1.0)), 1.0) * Globals[20];
}

