#version 120

uniform vec4 Globals[10];
varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = mix(Globals[3], Globals[4], vec4(v_TEXCOORD0.y * v_TEXCOORD0.y)) * v_COLOR0;
}

