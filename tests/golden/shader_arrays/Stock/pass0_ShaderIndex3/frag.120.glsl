#version 120

uniform vec4 Globals[15];
uniform sampler2D DetailSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(DetailSampler, v_TEXCOORD0 * vec2(4.0)) * Globals[4];
}

