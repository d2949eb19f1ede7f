#version 120

uniform vec4 Globals[7];
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4((Globals[4].xyz * Globals[5].x) * v_TEXCOORD0.x, Globals[4].w);
}

