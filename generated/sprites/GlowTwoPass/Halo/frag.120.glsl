#version 120

uniform vec4 Globals[10];
varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4((Globals[0].xyz * v_COLOR0.xyz) * ((1.0 - smoothstep(0.4000000059604644775390625, 1.0, length((v_TEXCOORD0 - Globals[1].xy) / (Globals[1].zw * Globals[2].y)))) * 0.5), 0.0);
}

