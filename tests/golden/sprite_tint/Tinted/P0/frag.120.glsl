#version 120

uniform vec4 Globals[6];
uniform sampler2D TextureSampler;

varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = (texture2D(TextureSampler, v_TEXCOORD0) * v_COLOR0) * Globals[0];
}

